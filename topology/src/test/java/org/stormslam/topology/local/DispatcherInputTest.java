package org.stormslam.topology.local;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.time.Duration;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.List;
import java.util.Map;
import java.util.concurrent.CountDownLatch;
import java.util.concurrent.ExecutorService;
import java.util.concurrent.Executors;
import java.util.concurrent.Future;
import java.util.concurrent.TimeUnit;
import org.apache.curator.framework.CuratorFramework;
import org.apache.curator.framework.CuratorFrameworkFactory;
import org.apache.curator.retry.RetryNTimes;
import org.apache.storm.Config;
import org.junit.jupiter.api.AfterAll;
import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.Test;
import org.stormslam.core.filter.UpdateGate;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.input.LogReaders;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.TestData;
import org.stormslam.core.wire.PoseReply;
import org.stormslam.core.wire.ScanFrame;
import org.stormslam.core.wire.ScanRefusal;
import org.stormslam.core.wire.WireCodec;
import org.stormslam.topology.settings.TopologySettings;
import org.stormslam.topology.testing.SerialReference;
import org.stormslam.topology.testing.TestConfigs;
import org.stormslam.topology.testing.WireGateway.Replies;
import org.stormslam.topology.testing.WireGateway;

/**
 * What the topology does with what comes from outside: bad frames (undecodable, truncated,
 * unknown version, another session's, another beam count, a scan again) are rejected — the scan
 * of another beam count with a refusal — and the run goes on exactly as without them; in real-time mode scans that arrive while the tasks are
 * busy are dropped, the latest is kept. One topology serves the tests' sessions, one after the
 * other and several at once, as it serves gateways that come and go: each session has its own
 * filter, none waits for another.
 */
class DispatcherInputTest {

  private static LocalStack stack;
  private static CuratorFramework zk;
  private static List<LaserReading> readings;

  @BeforeAll
  static void start() throws Exception {
    stack = LocalStack.start(null, null);
    zk = CuratorFrameworkFactory.newClient(stack.zkConnect(), new RetryNTimes(3, 200));
    zk.start();
    stack.submit("input", new TopologySettings(stack.amqpUrl(), stack.zkConnect(), null, 2,
            TestConfigs.acesExcerpt(), Duration.ofSeconds(60)),
        Map.of(Config.TOPOLOGY_TESTING_ALWAYS_TRY_SERIALIZE, true));
    readings = LogReaders.read(TestData.shipped("aces_300.clf"));
  }

  @AfterAll
  static void stop() {
    zk.close();
    stack.close();
  }

  @Test
  void badFramesAreRejectedAndTheRunGoesOnUnchanged() throws Exception {
    String session = "bad-input-" + System.nanoTime();
    byte[] valid = WireCodec.encode(new ScanFrame(session, 10_000, readings.get(3)));
    byte[] unknownVersion = valid.clone();
    unknownVersion[4] = 99;
    LaserParams narrow = new LaserParams(90, -1.5, 0.034, 0, 80, Pose2D.ZERO);
    byte[] wrongBeams = WireCodec.encode(new ScanFrame(session, 10_001,
        new LaserReading(1.0, Pose2D.ZERO, narrow, new float[90])));
    Map<Integer, List<byte[]>> junk = Map.of(
        0, List.of("not a frame".getBytes()),
        5, List.of(Arrays.copyOf(valid, valid.length / 2), unknownVersion),
        17, List.of(WireCodec.encode(new ScanFrame("someone-else", 3, readings.get(3))),
            WireCodec.encode(new ScanFrame(session, 3, readings.get(3)))),
        40, List.of(wrongBeams, new byte[0]));
    Replies replies = WireGateway.replay(stack.amqpUrl(), zk, session, readings, "lossless", 2,
        junk, Duration.ofSeconds(120));
    SerialReference.run(TestConfigs.acesExcerpt(), readings).assertSameAs(replies);
    // of the bad frames, only the one of another beam count breaks a per-session limit: the
    // others the cloud cannot attribute to a scan of this session (or has answered already)
    assertEquals(1, replies.refusals().size(), "refusals: " + replies.refusals());
    ScanRefusal refusal = replies.refusals().get(0);
    assertEquals(List.of(session, 10_001L, ScanRefusal.Reason.BEAM_COUNT),
        List.of(refusal.session(), refusal.sequence(), refusal.reason()));
    assertTrue(refusal.detail().startsWith("the scan has 90 beams"), refusal.detail());
  }

  @Test
  void sessionsAtOnceAreEachMappedAsTheSerialCoreMapsThem() throws Exception {
    ExecutorService gateways = Executors.newFixedThreadPool(3);
    try {
      List<Future<Replies>> sessions = new ArrayList<>();
      for (int k = 0; k < 3; k++) {
        String session = "at-once-" + k + "-" + System.nanoTime();
        sessions.add(gateways.submit(() -> WireGateway.replay(stack.amqpUrl(), zk, session,
            readings, 2, Duration.ofSeconds(180))));
      }
      SerialReference serial = SerialReference.run(TestConfigs.acesExcerpt(), readings);
      for (Future<Replies> session : sessions) {
        serial.assertSameAs(session.get(240, TimeUnit.SECONDS));
      }
    } finally {
      gateways.shutdownNow();
    }
  }

  @Test
  void aSessionThatStandsStillHoldsNoOtherUp() throws Exception {
    // the first gateway stops sending after 40 scans, still registered (a robot standing still):
    // a second is served to its end meanwhile, then the first goes on
    CountDownLatch paused = new CountDownLatch(1);
    CountDownLatch resume = new CountDownLatch(1);
    ExecutorService gateway = Executors.newSingleThreadExecutor();
    try {
      Future<Replies> standing = gateway.submit(() -> WireGateway.replay(stack.amqpUrl(), zk,
          "standing-" + System.nanoTime(), readings, "lossless", 2, Map.of(),
          Duration.ofSeconds(180), new WireGateway.Progress().pauseBefore(40, paused, resume),
          -1));
      assertTrue(paused.await(180, TimeUnit.SECONDS), "the first session reached its pause");
      Replies moving = WireGateway.replay(stack.amqpUrl(), zk, "moving-" + System.nanoTime(),
          readings, 2, Duration.ofSeconds(120));
      resume.countDown();
      SerialReference serial = SerialReference.run(TestConfigs.acesExcerpt(), readings);
      serial.assertSameAs(moving);
      serial.assertSameAs(standing.get(180, TimeUnit.SECONDS));
    } finally {
      resume.countDown();
      gateway.shutdownNow();
    }
  }

  @Test
  void realTimeModeGatesEveryScanAndDropsOnlySelectedOnesThatArriveWhileBusy() throws Exception {
    // every scan sent at once: the dispatcher is busy for nearly all of them
    Replies replies = WireGateway.replay(stack.amqpUrl(), zk, "realtime-" + System.nanoTime(),
        readings, "realtime", 0, Map.of(), Duration.ofSeconds(120));
    UpdateGate gate = new UpdateGate(TestConfigs.acesExcerpt());
    int selected = 0;
    for (int i = 0; i < readings.size(); i++) {
      boolean processed = gate.accept(readings.get(i));
      selected += processed ? 1 : 0;
      // what the gate rejects is answered at once; only a selected scan may be dropped
      assertTrue(processed || replies.poses().containsKey((long) i), "rejected scan " + i
          + " answered");
    }
    int answered = replies.poses().size();
    assertTrue(answered < readings.size(), "all " + answered + " scans sent at once, none dropped");
    assertTrue(readings.size() - answered < selected, "some selected scans were processed");
    assertTrue(replies.poses().containsKey(readings.size() - 1L), "the latest is answered");
    for (PoseReply r : replies.poses().values()) {
      assertTrue(r.pose().isFinite());
    }
    assertEquals(readings.size(), replies.trajectory().size(),
        "every scan went through the gate: the corrected trajectory covers them all");
  }
}
