package org.stormslam.topology.local;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.time.Duration;
import java.util.List;
import java.util.Map;
import org.apache.curator.framework.CuratorFramework;
import org.apache.curator.framework.CuratorFrameworkFactory;
import org.apache.curator.retry.RetryNTimes;
import org.apache.storm.Config;
import org.junit.jupiter.api.Test;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.input.LogReaders;
import org.stormslam.core.map.OccupancyMap;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.TestData;
import org.stormslam.core.wire.PoseReply;
import org.stormslam.topology.settings.TopologySettings;
import org.stormslam.topology.bolts.ScanMatcherBolt;
import org.stormslam.topology.testing.SerialReference;
import org.stormslam.topology.testing.TestConfigs;
import org.stormslam.topology.testing.WireGateway;
import org.stormslam.topology.testing.WireGateway.Replies;

/**
 * Still mapping when a worker dies: one of three ScanMatcher tasks stops answering in the
 * middle of the run. Its particles are dropped, the survivors resampled back to N over the two
 * live tasks, and every later step completes with them — no scan unanswered, no step
 * abandoned, and the trajectory stays with the serial core's.
 */
class LostTaskTest {

  private static final int SILENT_FROM_STEP = 8;

  @Test
  void theRunGoesOnWithTheLiveTasksWhenOneStopsAnswering() throws Exception {
    List<LaserReading> readings = LogReaders.read(TestData.shipped("aces_300.clf"));
    SlamConfig config = TestConfigs.acesExcerpt();
    Replies replies;
    try (LocalStack stack = LocalStack.start(null, null);
        CuratorFramework zk = CuratorFrameworkFactory.newClient(stack.zkConnect(),
            new RetryNTimes(3, 200))) {
      zk.start();
      stack.submit("lost-task", new TopologySettings(stack.amqpUrl(), stack.zkConnect(), null, 3,
              config, Duration.ofSeconds(2)),
          Map.of(Config.TOPOLOGY_TESTING_ALWAYS_TRY_SERIALIZE, true,
              ScanMatcherBolt.SILENT_TASK, "1:" + SILENT_FROM_STEP));
      replies = WireGateway.replay(stack.amqpUrl(), zk, "lost-task-" + System.nanoTime(),
          readings, 2, Duration.ofSeconds(120));
    }
    assertEquals(readings.size(), replies.poses().size(), "every scan answered");
    int afterLoss = 0;
    for (PoseReply r : replies.poses().values()) {
      if (r.timings().isEmpty()) {
        continue; // gated
      }
      assertTrue(r.timings().stream().noneMatch(t -> t.name().equals("abandoned")),
          "step " + r.step() + " abandoned");
      double live = SerialReference.timing(r, "live_tasks");
      assertEquals(r.step() < SILENT_FROM_STEP ? 3 : 2, live, "live tasks at step " + r.step());
      if (r.step() > SILENT_FROM_STEP) {
        afterLoss++;
      }
    }
    assertTrue(afterLoss > 20, "steps mapped after the loss: " + afterLoss);
    SerialReference serial = SerialReference.run(config, readings);
    Pose2D end = replies.trajectory().pose(replies.trajectory().size() - 1);
    Pose2D serialEnd = serial.trajectory().get(serial.trajectory().size() - 1).pose();
    assertTrue(Math.hypot(end.x() - serialEnd.x(), end.y() - serialEnd.y()) < 0.5,
        "end pose " + end + " vs the serial core's " + serialEnd);
    OccupancyMap map = replies.map().map();
    long occupied = 0;
    for (byte c : map.cells()) {
      occupied += c == OccupancyMap.OCCUPIED ? 1 : 0;
    }
    assertTrue(occupied > 1000, "a map of walls: " + occupied + " occupied cells");
  }
}
