package org.stormslam.topology.bolts;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.List;
import org.junit.jupiter.api.Test;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.wire.TrajectoryReply;
import org.stormslam.topology.ids.Components;
import org.stormslam.topology.ids.Streams;
import org.stormslam.topology.messages.BestPathMessage;
import org.stormslam.topology.messages.ReadingMessage;
import org.stormslam.topology.testing.BoltHarness;

class MapBuildingBoltTest {

  @Test
  void aScanTakenTwiceGetsThePoseOfItsFirstTakingAndTheMapGoesOn() throws Exception {
    // the dispatcher must not take a scan twice; a session's log that has one (as one did when
    // a dispatcher restarted right after a checkpoint) must cost a counter, not the map builder
    String session = "map-repeated";
    MapBuildingBolt bolt = new MapBuildingBolt();
    BoltHarness h = BoltHarness.prepare(bolt, Components.MAP_BUILDER, 0,
        BoltTests.settings(session, 2), BoltTests.inMemory());
    List<LaserReading> aces = BoltTests.aces();
    long[] sequences = {0, 1, 1, 2};
    for (int index = 0; index < sequences.length; index++) {
      LaserReading r = aces.get(index);
      bolt.execute(h.tuple(Components.DISPATCHER, 0, Streams.ODOMETRY, session, index,
          sequences[index], r.stamp(), r.odometry()));
    }
    LaserReading first = aces.get(0);
    bolt.execute(h.tuple(Components.DISPATCHER, 0, Streams.READINGS,
        new ReadingMessage(session, 0, 0, first, first.odometry(), Pose2D.ZERO)));
    bolt.execute(h.tuple(Components.RESAMPLER, 0, Streams.PATHS, new BestPathMessage(session, 0,
        0, new int[] {0}, new double[] {first.stamp()}, new Pose2D[] {first.odometry()})));
    assertTrue(h.collector.errors.isEmpty(), "errors: " + h.collector.errors);
    List<List<Object>> maps = h.collector.on(Streams.MAPS);
    assertEquals(1, maps.size(), "one map and trajectory");
    TrajectoryReply trajectory = (TrajectoryReply) maps.get(0).get(1);
    assertArrayEquals(new long[] {0, 1, 2}, trajectory.sequences());
    // scan 1 at its first taking (reading 1), dead-reckoned from reading 0
    Pose2D expected = first.odometry().oplus(aces.get(1).odometry().ominus(first.odometry()));
    assertEquals(expected.x(), trajectory.poses()[1].x(), 1e-9);
    assertEquals(expected.y(), trajectory.poses()[1].y(), 1e-9);
    bolt.cleanup();
  }
}
