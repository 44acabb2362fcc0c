package org.stormslam.topology.bolts;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.ArrayList;
import java.util.HashMap;
import java.util.List;
import java.util.Map;
import org.junit.jupiter.api.Test;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.MapRelocalizer;
import org.stormslam.core.filter.Trajectories;
import org.stormslam.core.filter.TrajectoryNode;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.map.MapBuilder;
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
          sequences[index], r.stamp(), r.odometry(), null));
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

  @Test
  void whenTheStepsStopTheTrajectoryIsSettledWithTheReadingsBetweenMatchedOnTheMap()
      throws Exception {
    String session = "map-settled";
    SlamConfig config = BoltTests.config();
    MapBuildingBolt bolt = new MapBuildingBolt();
    BoltHarness h = BoltHarness.prepare(bolt, Components.MAP_BUILDER, 0,
        BoltTests.settings(session, 2), BoltTests.inMemory());
    List<LaserReading> aces = BoltTests.aces().subList(0, 21);
    List<StampedPose> odometry = new ArrayList<>();
    Map<Integer, LaserReading> between = new HashMap<>();
    for (int index = 0; index < aces.size(); index++) {
      LaserReading r = aces.get(index);
      boolean processed = index == 0 || index == 20;
      odometry.add(new StampedPose(r.stamp(), r.odometry()));
      if (!processed) {
        between.put(index, r);
      }
      bolt.execute(h.tuple(Components.DISPATCHER, 0, Streams.ODOMETRY, session, index,
          (long) index, r.stamp(), r.odometry(), processed ? null : r));
      if (processed) {
        bolt.execute(h.tuple(Components.DISPATCHER, 0, Streams.READINGS,
            new ReadingMessage(session, index == 0 ? 0 : 1, index, r, r.odometry(), Pose2D.ZERO)));
      }
    }
    // the match at reading 20 is 8 cm and 0.03 rad away from where the odometry went
    Pose2D start = aces.get(0).odometry();
    Pose2D matched = aces.get(20).odometry().oplus(new Pose2D(0.08, -0.03, 0.03));
    bolt.execute(h.tuple(Components.RESAMPLER, 0, Streams.PATHS, new BestPathMessage(session, 0,
        0, new int[] {0}, new double[] {aces.get(0).stamp()}, new Pose2D[] {start})));
    bolt.execute(h.tuple(Components.RESAMPLER, 0, Streams.PATHS, new BestPathMessage(session, 1,
        1, new int[] {20}, new double[] {aces.get(20).stamp()}, new Pose2D[] {matched})));
    for (int tick = 0; tick < 3; tick++) {
      bolt.execute(h.tick());
    }
    assertTrue(h.collector.errors.isEmpty(), "errors: " + h.collector.errors);
    List<TrajectoryReply> replies = h.collector.on(Streams.MAPS).stream()
        .map(v -> (TrajectoryReply) v.get(1)).toList();
    TrajectoryReply settled = replies.get(replies.size() - 1);
    assertTrue(settled.settled() && settled.step() == 1, settled.toString());
    assertEquals(1, replies.stream().filter(TrajectoryReply::settled).count(),
        "settled once: a quiet session is not settled again");

    // the serial core's end of run: the same map, the same matches
    TrajectoryNode leaf = new TrajectoryNode(new TrajectoryNode(null, 0, aces.get(0).stamp(),
        start), 20, aces.get(20).stamp(), matched);
    MapBuilder map = new MapBuilder(config);
    map.update(List.of(start, matched), List.of(aces.get(0), aces.get(20)));
    List<StampedPose> serial = Trajectories.assemble(odometry, leaf, true, true,
        new MapRelocalizer(map.grid(), config, between::get), config.matchBetweenSigma());
    List<StampedPose> reckoned = Trajectories.assemble(odometry, leaf, true, true);
    int moved = 0;
    for (int k = 0; k < aces.size(); k++) {
      assertEquals(serial.get(k).pose(), settled.pose(k), "reading " + k);
      moved += serial.get(k).pose().equals(reckoned.get(k).pose()) ? 0 : 1;
    }
    assertTrue(moved > 5, moved + " readings moved by their matches");
    bolt.cleanup();
  }
}
