package org.stormslam.topology.step;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.time.Duration;
import java.util.ArrayList;
import java.util.List;
import java.util.Map;
import java.util.concurrent.ConcurrentHashMap;
import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.Test;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.UpdateGate;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.input.LogReaders;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.TestData;
import org.stormslam.core.wire.PoseReply;
import org.stormslam.core.wire.ScanFrame;
import org.stormslam.core.wire.ScanRefusal;
import org.stormslam.core.wire.ScanRefusal.Reason;
import org.stormslam.topology.messages.ReadingMessage;
import org.stormslam.topology.messages.ReadyMessage;
import org.stormslam.topology.messages.RewindMessage;
import org.stormslam.topology.messages.StepOutcome;
import org.stormslam.topology.checkpoint.Checkpoints;
import org.stormslam.topology.kryo.SlamKryo;
import org.stormslam.topology.messages.ParticleValuesMessage;
import org.stormslam.topology.messages.TaskCheckpoint;
import org.stormslam.topology.testing.TestConfigs;

class DispatchSessionTest {

  private static final String SESSION = "dispatch-session-test";

  /** What the dispatcher sent. */
  private static final class Sent implements DispatchSession.Out {
    final List<ReadingMessage> readings = new ArrayList<>();
    final List<PoseReply> answers = new ArrayList<>();
    final List<ScanRefusal> refusals = new ArrayList<>();

    @Override
    public void odometry(
        String session, int readingIndex, long sequence, LaserReading r, boolean processed) {}

    @Override
    public void reading(ReadingMessage m) {
      readings.add(m);
    }

    @Override
    public void answer(PoseReply reply) {
      answers.add(reply);
    }

    @Override
    public void refuse(ScanRefusal refusal) {
      refusals.add(refusal);
    }

    @Override
    public void rewind(RewindMessage r) {}
  }

  private static final SlamConfig CONFIG = TestConfigs.acesExcerpt();
  private static List<LaserReading> readings;

  @BeforeAll
  static void readTheAcesExcerpt() throws IOException {
    readings = LogReaders.read(TestData.shipped("aces_300.clf"));
  }

  /** A session of one task, without checkpoints, counting its events into {@code counted}. */
  private static DispatchSession session(boolean realtime, Map<String, Long> counted) {
    return new DispatchSession(SESSION, realtime, CONFIG, Duration.ofSeconds(10), 1,
        e -> counted.merge(e, 1L, Long::sum), null);
  }

  @Test
  void inRealTimeABurstIsGatedAtOnceAndOnlyTheNewestSelectedScanWaits() throws Exception {
    Map<String, Long> counted = new ConcurrentHashMap<>();
    DispatchSession d = session(true, counted);
    Sent sent = new Sent();
    // which scans a lossless run processes: the gate on every scan, in order
    UpdateGate gate = new UpdateGate(CONFIG);
    List<Integer> selected = new ArrayList<>();
    for (int i = 0; i < readings.size(); i++) {
      if (gate.accept(readings.get(i))) {
        selected.add(i);
      }
    }
    assertTrue(selected.size() > 20, "the excerpt selects " + selected.size());
    int burst = selected.get(3);
    d.scan(new ScanFrame(SESSION, 0, readings.get(0)));
    d.drain(sent);
    completeStep(d, sent, 0);
    d.scan(new ScanFrame(SESSION, 1, readings.get(1)));
    d.drain(sent);
    assertEquals(1, sent.readings.size(), "step 0 done, scan 1 answered: nothing in flight");
    // the step of the next selected scan is in flight while the rest of the burst arrives
    for (int i = 2; i <= burst; i++) {
      d.scan(new ScanFrame(SESSION, i, readings.get(i)));
      d.drain(sent);
    }
    assertEquals(2, sent.readings.size(), "one step in flight");
    assertEquals(selected.get(1), sent.readings.get(1).readingIndex());
    // every scan the gate rejects was answered at once, the step's own scan is not yet
    long answeredRejected = sent.answers.stream().filter(a -> a.timings().isEmpty()).count();
    assertEquals(burst + 1 - 4, answeredRejected,
        "every scan but the four selected ones (step 0's, the one in flight, the dropped and the"
        + " waiting one): " + selected);
    assertEquals(1L, counted.get("dropped"), "selected scan " + selected.get(2)
        + " was dropped for the newer " + selected.get(3));
    completeStep(d, sent, 1);
    assertEquals(3, sent.readings.size(), "the newest selected scan is taken next");
    ReadingMessage next = sent.readings.get(2);
    assertEquals(burst, next.readingIndex());
    assertEquals(selected.get(1), readings.indexOf(readings.stream()
        .filter(r -> r.odometry().equals(next.previousOdometry())).findFirst().orElseThrow()),
        "the particles move from the last processed reading");
    Pose2D alone = noiseOf(selected.get(2), burst);
    assertTrue(next.motionNoise().x() > alone.x() && next.motionNoise().theta() > alone.theta(),
        "the dropped leg's noise is added: " + next.motionNoise() + " vs " + alone);
    // its answer comes when its step ends, although later scans were answered before it
    completeStep(d, sent, 2);
    PoseReply last = sent.answers.get(sent.answers.size() - 1);
    assertEquals(List.of((long) burst, 2L), List.of(last.sequence(), last.step()));
    assertEquals(new Pose2D(2, 0, 0), last.pose());
  }

  /** A lossless session whose first step is done, its answer in {@code sent}. */
  private static DispatchSession afterTheFirstStep(Map<String, Long> counted, Sent sent) {
    DispatchSession d = session(false, counted);
    d.scan(new ScanFrame(SESSION, 0, readings.get(0)));
    d.drain(sent);
    completeStep(d, sent, 0);
    return d;
  }

  @Test
  void aScanOutsideTheMapsExtentIsRefusedAndCountedAndTheSessionGoesOn() throws Exception {
    Map<String, Long> counted = new ConcurrentHashMap<>();
    Sent sent = new Sent();
    DispatchSession d = afterTheFirstStep(counted, sent);
    LaserReading r = readings.get(1);
    Pose2D far = new Pose2D(r.odometry().x() + 1e7, r.odometry().y(), r.odometry().theta());
    ScanFrame farScan =
        new ScanFrame(SESSION, 1, new LaserReading(r.stamp(), far, r.laser(), r.ranges()));
    d.scan(farScan);
    d.drain(sent);
    assertEquals(1L, counted.get("rejected"));
    assertEquals(1, sent.readings.size(), "nothing of it reached a task");
    assertEquals(1, sent.answers.size(), "no pose for it");
    ScanRefusal refusal = sent.refusals.get(0);
    assertEquals(List.of(SESSION, 1L, Reason.MAP_EXTENT),
        List.of(refusal.session(), refusal.sequence(), refusal.reason()));
    assertTrue(refusal.detail().contains("outside the map's extent"), refusal.detail());
    d.scan(farScan);
    d.drain(sent);
    assertEquals(List.of(refusal, refusal), sent.refusals, "sent again, refused again");
    d.scan(new ScanFrame(SESSION, 1, readings.get(1)));
    d.drain(sent);
    assertEquals(2, sent.answers.size(), "the same scan within the extent is taken");
  }

  @Test
  void aScanWithAnotherBeamCountThanTheSessionsFirstIsRefused() throws Exception {
    Map<String, Long> counted = new ConcurrentHashMap<>();
    Sent sent = new Sent();
    DispatchSession d = afterTheFirstStep(counted, sent);
    LaserReading r = readings.get(1);
    LaserParams l = r.laser();
    LaserParams fewer = new LaserParams(l.beamCount() - 1, l.angleMin(), l.angleIncrement(),
        l.rangeMin(), l.rangeMax(), l.mounting());
    float[] ranges = java.util.Arrays.copyOf(r.ranges(), l.beamCount() - 1);
    d.scan(new ScanFrame(SESSION, 1, new LaserReading(r.stamp(), r.odometry(), fewer, ranges)));
    d.drain(sent);
    assertEquals(1L, counted.get("rejected"));
    assertEquals(1, sent.refusals.size());
    ScanRefusal refusal = sent.refusals.get(0);
    assertEquals(Reason.BEAM_COUNT, refusal.reason());
    assertEquals("the scan has " + (l.beamCount() - 1) + " beams, the session's first had "
        + l.beamCount(), refusal.detail());
    d.scan(new ScanFrame(SESSION, 2, readings.get(2)));
    d.drain(sent);
    assertEquals(2, sent.answers.size(), "the next scan is taken");
  }

  @Test
  void scansFasterThanTheSessionsRateLimitAreRefused() throws Exception {
    Map<String, Long> counted = new ConcurrentHashMap<>();
    Sent sent = new Sent();
    DispatchSession d = afterTheFirstStep(counted, sent).limitScanRate(new ScanRate(2));
    long t = 1_000_000_000L;
    for (int seq = 1; seq <= 3; seq++) {
      d.scan(new ScanFrame(SESSION, seq, readings.get(seq)), t);
    }
    d.drain(sent);
    assertEquals(1L, counted.get("rejected"));
    ScanRefusal refusal = sent.refusals.get(0);
    assertEquals(List.of(3L, Reason.SCAN_RATE), List.of(refusal.sequence(), refusal.reason()));
    assertEquals("the session sends more than 2 scans a second (the topology's --max-scan-rate)",
        refusal.detail());
    d.scan(new ScanFrame(SESSION, 3, readings.get(3)), t + 500_000_000L);
    d.drain(sent);
    assertEquals(1, sent.refusals.size(), "half a second later it is within the limit");
    assertEquals(4, sent.answers.size(), "the first step's scan and scans 1 to 3 answered");
  }

  /**
   * The worker dies right after a checkpoint step's answer went out — lost on the way — and
   * before any later scan was taken. The gateway sends that scan again: the restarted dispatcher
   * answers it again, as the first time, and does not take it a second time (the filter would
   * see it twice and the scan log hold it twice, which the restored map builder cannot take).
   */
  @Test
  void aScanSentAgainRightAfterACheckpointAndARestartIsAnsweredAgainNotTakenAgain() {
    String session = SESSION + "-restart-after-checkpoint";
    Checkpoints checkpoints = Checkpoints.fromStormConf(
        Map.of(Checkpoints.KEY_STORE, "memory", Checkpoints.KEY_INTERVAL, 5));
    Map<String, Long> counted = new ConcurrentHashMap<>();
    DispatchSession d = new DispatchSession(session, false, CONFIG, Duration.ofSeconds(10), 1,
        e -> counted.merge(e, 1L, Long::sum), checkpoints);
    Sent sent = new Sent();
    long step = 0;
    int i = 0;
    while (step < 5) { // steps 0 … 4: the checkpoint of step 4 is the last thing done
      d.scan(new ScanFrame(session, i, readings.get(i)));
      d.drain(sent);
      if (sent.readings.size() > step) {
        if (checkpoints.isCheckpoint(step)) { // the task's and the resampler's parts
          checkpoints.store().put(session, Checkpoints.taskKey(step, 0), SlamKryo.encode(
              SlamKryo.create(), new TaskCheckpoint(
                  new ParticleValuesMessage(session, step, 0, List.of()), List.of())));
          checkpoints.store().put(session, Checkpoints.resamplerKey(step), new byte[1]);
        }
        completeStep(d, sent, session, step++);
      }
      i++;
    }
    long checkpointed = i - 1;
    PoseReply lost = sent.answers.get(sent.answers.size() - 1);
    assertEquals(checkpointed, lost.sequence(), "the checkpoint step's scan was answered last");
    assertEquals(4L, checkpoints.lastComplete(session), "checkpoint 4 is complete: " + counted);

    DispatchSession restarted = DispatchSession.resume(session, false, CONFIG,
        Duration.ofSeconds(10), 1, e -> counted.merge(e, 1L, Long::sum), checkpoints);
    Sent after = new Sent();
    restarted.scan(new ScanFrame(session, checkpointed, readings.get(i - 1)));
    restarted.drain(after);
    assertEquals(List.of(checkpointed), after.answers.stream().map(PoseReply::sequence).toList(),
        "answered again");
    assertEquals(lost.pose(), after.answers.get(0).pose());
    assertEquals(lost.step(), after.answers.get(0).step());
    assertTrue(after.readings.isEmpty(), "not taken again: " + after.readings);
    assertEquals(1, checkpoints.scansFrom(session, 0).stream()
        .filter(t -> t.sequence() == checkpointed).count(), "logged once");
    checkpoints.store().deleteSession(session);
  }

  /** The gate's motion noise for {@code to}, had {@code from} been processed. */
  private static Pose2D noiseOf(int from, int to) {
    UpdateGate g = new UpdateGate(CONFIG);
    g.accept(readings.get(from));
    for (int i = from + 1; i <= to; i++) {
      g.accept(readings.get(i));
    }
    return g.motionNoise();
  }

  private static void completeStep(DispatchSession d, Sent sent, long step) {
    completeStep(d, sent, SESSION, step);
  }

  private static void completeStep(DispatchSession d, Sent sent, String session, long step) {
    d.outcome(new StepOutcome(session, step, new Pose2D(step, 0, 0), new double[9], List.of(),
        new int[] {0}));
    d.ready(new ReadyMessage(session, step, 0, 1, 0, true));
    d.drain(sent);
  }
}
