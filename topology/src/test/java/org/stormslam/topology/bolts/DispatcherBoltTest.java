package org.stormslam.topology.bolts;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.nio.charset.StandardCharsets;
import java.util.List;
import org.junit.jupiter.api.Test;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.wire.PoseReply;
import org.stormslam.core.wire.ScanFrame;
import org.stormslam.core.wire.WireCodec;
import org.stormslam.topology.ids.Components;
import org.stormslam.topology.ids.Streams;
import org.stormslam.topology.messages.ReadingMessage;
import org.stormslam.topology.messages.ReadyMessage;
import org.stormslam.topology.messages.StepOutcome;
import org.stormslam.topology.testing.BoltHarness;

class DispatcherBoltTest {

  private static final String SESSION = "dispatch-test";

  private static BoltHarness harness(DispatcherBolt bolt) {
    return BoltHarness.prepare(bolt, Components.DISPATCHER, 0,
        BoltTests.settings(SESSION, 2), BoltTests.inMemory());
  }

  private static Object[] scan(long sequence, LaserReading r) {
    return new Object[] {SESSION, "lossless",
        WireCodec.encode(new ScanFrame(SESSION, sequence, r))};
  }

  @Test
  void theFirstScanStartsAStepForEveryTaskAndNothingElseIsTakenUntilItEnds() throws Exception {
    DispatcherBolt bolt = new DispatcherBolt();
    BoltHarness h = harness(bolt);
    List<LaserReading> aces = BoltTests.aces();
    bolt.execute(h.tuple(Components.SPOUT, 0, "default", scan(0, aces.get(0))));
    bolt.execute(h.tuple(Components.SPOUT, 0, "default", scan(1, aces.get(1))));
    List<ReadingMessage> readings = h.collector.messages(Streams.READINGS, ReadingMessage.class);
    assertEquals(1, readings.size(), "one step in flight");
    assertEquals(0, readings.get(0).step());
    assertEquals(1, h.collector.on(Streams.ODOMETRY).size());
    assertEquals(0, h.collector.on(Streams.POSES).size(), "no answer before the step ends");

    Pose2D best = new Pose2D(1, 2, 0.5);
    bolt.execute(h.tuple(Components.RESAMPLER, 0, Streams.OUTCOMES,
        new StepOutcome(SESSION, 0, best, new double[9], List.of(), new int[] {0, 1})));
    bolt.execute(h.tuple(Components.SCAN_MATCHER, 0, Streams.READY,
        new ReadyMessage(SESSION, 0, 0, 1, 0, true)));
    assertEquals(0, h.collector.on(Streams.POSES).size(), "task 1 is not ready yet");
    bolt.execute(h.tuple(Components.SCAN_MATCHER, 1, Streams.READY,
        new ReadyMessage(SESSION, 0, 1, 1, 0, true)));
    List<PoseReply> poses = h.collector.messages(Streams.POSES, PoseReply.class);
    assertEquals(best, poses.get(0).pose(), "step 0 answered with the resampler's best pose");
    // then the waiting scan is taken: barely moved, it is gated out and answered at once with
    // the last best pose composed with the odometry since
    assertEquals(2, poses.size());
    assertEquals(1, poses.get(1).sequence());
    Pose2D since = aces.get(1).odometry().ominus(aces.get(0).odometry());
    assertEquals(best.oplus(since), poses.get(1).pose());
    assertEquals(2, h.collector.on(Streams.ODOMETRY).size());
    assertEquals(1, h.collector.on(Streams.READINGS).size(), "no second step");
  }

  @Test
  void badFramesAndStaleMessagesAreCountedNotActedOn() throws Exception {
    DispatcherBolt bolt = new DispatcherBolt();
    BoltHarness h = harness(bolt);
    bolt.execute(h.tuple(Components.SPOUT, 0, "default", SESSION, "lossless",
        "not a frame".getBytes(StandardCharsets.US_ASCII)));
    bolt.execute(h.tuple(Components.SCAN_MATCHER, 0, Streams.READY,
        new ReadyMessage(SESSION, 4, 0, 1, 0, true)));
    bolt.execute(h.tick());
    assertTrue(h.collector.on(Streams.READINGS).isEmpty());
    assertTrue(h.collector.on(Streams.POSES).isEmpty());
    assertTrue(h.collector.errors.isEmpty());
  }

  @Test
  void aScanSentAgainIsNotTakenTwiceButItsAnswerGoesAgain() throws Exception {
    DispatcherBolt bolt = new DispatcherBolt();
    BoltHarness h = harness(bolt);
    List<LaserReading> aces = BoltTests.aces();
    bolt.execute(h.tuple(Components.SPOUT, 0, "default", scan(0, aces.get(0))));
    bolt.execute(h.tuple(Components.RESAMPLER, 0, Streams.OUTCOMES,
        new StepOutcome(SESSION, 0, new Pose2D(1, 2, 0.5), new double[9], List.of(),
            new int[] {0, 1})));
    for (int t = 0; t < 2; t++) {
      bolt.execute(h.tuple(Components.SCAN_MATCHER, t, Streams.READY,
          new ReadyMessage(SESSION, 0, t, 1, 0, true)));
    }
    bolt.execute(h.tuple(Components.SPOUT, 0, "default", scan(1, aces.get(1))));
    List<PoseReply> first = h.collector.messages(Streams.POSES, PoseReply.class);
    assertEquals(List.of(0L, 1L), first.stream().map(PoseReply::sequence).toList());

    // the gateway did not get them (a broker restart, a resumed gateway): it sends both again
    bolt.execute(h.tuple(Components.SPOUT, 0, "default", scan(0, aces.get(0))));
    bolt.execute(h.tuple(Components.SPOUT, 0, "default", scan(1, aces.get(1))));
    List<PoseReply> all = h.collector.messages(Streams.POSES, PoseReply.class);
    assertEquals(4, all.size());
    for (int k = 0; k < 2; k++) {
      assertEquals(first.get(k).sequence(), all.get(2 + k).sequence());
      assertEquals(first.get(k).step(), all.get(2 + k).step());
      assertEquals(first.get(k).pose(), all.get(2 + k).pose(), "the same answer again");
    }
    assertEquals(1, h.collector.on(Streams.READINGS).size(), "no step taken again");
    assertEquals(2, h.collector.on(Streams.ODOMETRY).size(), "no reading taken again");
  }
}
