package org.stormslam.topology.testing;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertNotNull;

import java.util.ArrayList;
import java.util.List;
import java.util.Optional;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.SlamProcessor;
import org.stormslam.core.filter.SlamProcessor.StepResult;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.map.OccupancyMap;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.wire.PoseReply;
import org.stormslam.core.wire.PoseReply.Timing;
import org.stormslam.topology.testing.WireGateway.Replies;

/** The serial core's answers for a run, and the check that a topology gave the same ones. */
public record SerialReference(List<StepResult> steps, int resamplings,
    List<StampedPose> trajectory, OccupancyMap map) {

  public static SerialReference run(SlamConfig config, List<LaserReading> readings) {
    SlamProcessor processor = new SlamProcessor(config);
    List<StepResult> steps = new ArrayList<>();
    int resamplings = 0;
    for (LaserReading r : readings) {
      Optional<StepResult> s = processor.process(r);
      steps.add(s.orElse(null));
      if (s.isPresent() && s.get().report().resampled()) {
        resamplings++;
      }
    }
    return new SerialReference(steps, resamplings, processor.trajectory(), processor.map());
  }

  /**
   * Every scan answered; at processed readings the best pose, the covariance and whether the
   * step resampled as the serial core's; the final trajectory and map equal, bit for bit.
   */
  public void assertSameAs(Replies replies) {
    assertEquals(steps.size(), replies.poses().size(), "a pose reply for every scan");
    int resampled = 0;
    for (int i = 0; i < steps.size(); i++) {
      PoseReply reply = replies.poses().get((long) i);
      assertNotNull(reply, "reply to scan " + i);
      StepResult step = steps.get(i);
      if (step != null) {
        assertEquals(step.bestPose(), reply.pose(), "best pose of scan " + i);
        assertArrayEquals(step.estimate().covariance(), reply.covariance(), "covariance " + i);
        boolean r = timing(reply, "resampled") == 1;
        assertEquals(step.report().resampled(), r, "resampled at scan " + i);
        resampled += r ? 1 : 0;
      }
    }
    assertEquals(resamplings, resampled);
    assertEquals(trajectory.size(), replies.trajectory().size(), "trajectory length");
    for (int i = 0; i < trajectory.size(); i++) {
      assertEquals(i, replies.trajectory().sequence(i));
      assertEquals(trajectory.get(i).pose(), replies.trajectory().pose(i), "corrected pose " + i);
    }
    OccupancyMap got = replies.map().map();
    assertEquals(List.of(map.width(), map.height(), map.resolution(), map.originX(),
        map.originY()), List.of(got.width(), got.height(), got.resolution(), got.originX(),
        got.originY()), "map geometry");
    assertArrayEquals(map.cells(), got.cells(), "map cells");
  }

  /** A named entry of a pose reply's timing trace. */
  public static double timing(PoseReply reply, String name) {
    for (Timing t : reply.timings()) {
      if (t.name().equals(name)) {
        return t.millis();
      }
    }
    throw new AssertionError("no " + name + " in the trace of scan " + reply.sequence());
  }
}
