package org.stormslam.topology.step;

import java.time.Duration;
import java.util.ArrayDeque;
import java.util.ArrayList;
import java.util.Deque;
import java.util.HashMap;
import java.util.HashSet;
import java.util.LinkedHashMap;
import java.util.List;
import java.util.Map;
import java.util.Set;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.UpdateGate;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.wire.PoseReply.Timing;
import org.stormslam.core.wire.PoseReply;
import org.stormslam.core.wire.ScanFrame;
import org.stormslam.topology.checkpoint.Checkpoints;
import org.stormslam.topology.messages.ReadingMessage;
import org.stormslam.topology.messages.ReadyMessage;
import org.stormslam.topology.messages.RewindMessage;
import org.stormslam.topology.messages.StepOutcome;

/**
 * The dispatcher's side of one session: validates its scans, applies the update gate, starts a
 * step for each processed reading and finishes it when every live task is ready and the
 * resampler has reported; only then does it take the next scan. Scans that arrive meanwhile
 * wait in order (lossless) or, in real-time mode, only the latest waits and the others are
 * dropped (counted).
 *
 * <p>Every scan it takes in lossless mode is answered with a pose reply: processed ones with
 * the step's best pose and timing trace, gated ones with the last best pose composed with the
 * odometry since (the gateway's window needs an answer to every scan).
 */
public final class DispatchSession {

  private static final Logger LOG = LoggerFactory.getLogger(DispatchSession.class);
  /**
   * Answers kept for scans sent again: a lossless gateway has at most its window (default 2)
   * unanswered, so only the last few can be asked for again.
   */
  private static final int RECENT_ANSWERS = 64;

  /** Where the session's results go (the bolt's streams). */
  public interface Out {
    /** Every reading taken, processed or not (the map builder composes odometry with it). */
    void odometry(String session, int readingIndex, long sequence, LaserReading reading);

    /** A processed reading for every ScanMatcher task. */
    void reading(ReadingMessage m);

    /** The answer to one scan. */
    void answer(PoseReply reply);

    /**
     * Every participant goes back to a checkpoint; sent to every ScanMatcher task before the
     * readings done again (which follow it in order).
     */
    void rewind(RewindMessage r);
  }

  /**
   * The dispatcher's state after a checkpoint step (or at the start), and the scans it took
   * since: a rewind to that checkpoint takes them again.
   */
  private record Snapshot(UpdateGate gate, int nextReadingIndex, long step,
      Pose2D previousOdometry, Pose2D lastBest, Pose2D lastBestOdometry, double[] lastCovariance,
      long lastStep) {}

  private final String session;
  private final boolean realtime;
  private final Duration stepTimeout;
  private final StepEvents events;
  private final Checkpoints checkpoints;
  private UpdateGate gate;
  private Snapshot snapshot;
  private final List<ScanFrame> takenSinceSnapshot = new ArrayList<>();
  /**
   * The latest answers, by sequence: a gateway sends a scan again when its answer did not reach
   * it (lost in a broker restart, or sent while the gateway was away and resuming); the scan is
   * not taken twice, but its answer goes again, exactly as the first time.
   */
  private final Map<Long, PoseReply> recentAnswers = new LinkedHashMap<>() {
    @Override
    protected boolean removeEldestEntry(Map.Entry<Long, PoseReply> eldest) {
      return size() > RECENT_ANSWERS;
    }
  };
  private final List<PoseReply> answerAgain = new ArrayList<>();
  /** The highest sequence answered: scans taken again after a rewind are not answered twice. */
  private long answeredThrough = -1;
  /** The rewind under way: waiting for every live task to have gone back. */
  private RewindMessage rewinding;
  private long rewindingSince;
  private final Set<Integer> rewound = new HashSet<>();
  /** The step being completed is a complete checkpoint: snapshot once it is over. */
  private boolean checkpointed;
  private final Deque<ScanFrame> pending = new ArrayDeque<>();
  private LaserParams laser;
  private long lastSequence = -1;
  private int nextReadingIndex;
  private long step;
  private Pose2D previousOdometry;
  // the step in flight
  private ScanFrame current;
  private long dispatchedAt;
  private final Map<Integer, ReadyMessage> ready = new HashMap<>();
  private StepOutcome outcome;
  // the last step's answer, for composing gated scans' poses
  private Pose2D lastBest;
  private Pose2D lastBestOdometry;
  private double[] lastCovariance;
  private long lastStep;

  /**
   * @param checkpoints the session's checkpoints (this session marks each one complete when
   *     its step is over, and keeps the scans since the last for a rewind); null: none
   */
  public DispatchSession(String session, boolean realtime, SlamConfig config,
      Duration stepTimeout, StepEvents events, Checkpoints checkpoints) {
    this.session = session;
    this.realtime = realtime;
    this.stepTimeout = stepTimeout;
    this.events = events;
    this.checkpoints = checkpoints;
    this.gate = new UpdateGate(config);
    if (checkpoints != null) {
      takeSnapshot();
    }
  }

  private void takeSnapshot() {
    snapshot = new Snapshot(gate.copy(), nextReadingIndex, step, previousOdometry, lastBest,
        lastBestOdometry, lastCovariance, lastStep);
    takenSinceSnapshot.clear();
  }

  public String session() {
    return session;
  }

  public long steps() {
    return step;
  }

  private boolean busy() {
    return current != null;
  }

  /** A decoded scan of this session; an invalid or repeated one is rejected and counted. */
  public void scan(ScanFrame frame) {
    LaserParams l = frame.reading().laser();
    if (laser == null) {
      laser = l;
    } else if (laser.beamCount() != l.beamCount()) {
      reject("scan " + frame.sequence() + " has " + l.beamCount()
          + " beams, the session's first had " + laser.beamCount());
      return;
    }
    if (frame.sequence() <= lastSequence) {
      PoseReply answered = recentAnswers.get(frame.sequence());
      if (answered != null) {
        events.count("answered_again");
        answerAgain.add(answered);
        return;
      }
      events.count("stale");
      LOG.warn("session {}: scan {} again (or out of order after {}): discarded", session,
          frame.sequence(), lastSequence);
      return;
    }
    lastSequence = frame.sequence();
    if (realtime && busy() && !pending.isEmpty()) {
      pending.clear();
      events.count("dropped");
    }
    pending.add(frame);
  }

  /** Counts and logs a scan that cannot be taken. */
  private void reject(String why) {
    events.count("rejected");
    LOG.warn("session {}: rejected: {}", session, why);
  }

  public void ready(ReadyMessage m) {
    if (rewinding != null && m.session().equals(session)
        && m.step() == rewinding.abortedStep()) {
      rewound.add(m.taskId());
      return;
    }
    if (!inFlight(m.session(), m.step())) {
      events.count("stale");
      return;
    }
    if (ready.putIfAbsent(m.taskId(), m) != null) {
      events.count("stale");
    }
  }

  public void outcome(StepOutcome m) {
    if (!inFlight(m.session(), m.step()) || outcome != null) {
      events.count("stale");
      return;
    }
    outcome = m;
  }

  private boolean inFlight(String s, long st) {
    return busy() && session.equals(s) && step == st;
  }

  /**
   * The resampler gave up the step in flight: once every live task has gone back to the
   * checkpoint, this session goes back too and takes the scans since again.
   */
  public void rewind(RewindMessage r) {
    if (!r.session().equals(session) || checkpoints == null || !busy()
        || r.abortedStep() != step || r.toStep() != snapshot.step() - 1) {
      events.count("stale");
      LOG.warn("session {}: rewind of step {} to {} does not match step {} / checkpoint {}",
          session, r.abortedStep(), r.toStep(), step, snapshot == null ? "-" : snapshot.step() - 1);
      return;
    }
    rewinding = r;
    rewindingSince = System.nanoTime();
    rewound.clear();
    // a task's ready may come before the resampler's word: for an aborted step it can only be
    // the task's confirmation that it went back
    rewound.addAll(ready.keySet());
  }

  private boolean rewoundEverywhere() {
    for (int t : rewinding.liveTasks()) {
      if (!rewound.contains(t)) {
        return false;
      }
    }
    return true;
  }

  /**
   * Goes back to the snapshot of the last complete checkpoint and tells every task (again: a
   * task that missed the resampler's word goes back now; one that did not changes nothing);
   * the scans taken since are taken again.
   */
  private void goBack(RewindMessage r, Out out) {
    out.rewind(r);
    LOG.warn("session {}: step {} given up, back to checkpoint {}: {} scans taken again",
        session, step, snapshot.step() - 1, takenSinceSnapshot.size());
    events.count("rewinds");
    gate = snapshot.gate().copy();
    nextReadingIndex = snapshot.nextReadingIndex();
    step = snapshot.step();
    previousOdometry = snapshot.previousOdometry();
    lastBest = snapshot.lastBest();
    lastBestOdometry = snapshot.lastBestOdometry();
    lastCovariance = snapshot.lastCovariance();
    lastStep = snapshot.lastStep();
    for (int k = takenSinceSnapshot.size() - 1; k >= 0; k--) {
      pending.addFirst(takenSinceSnapshot.get(k));
    }
    takenSinceSnapshot.clear();
    current = null;
    outcome = null;
    ready.clear();
    rewinding = null;
  }

  /** Finishes the step in flight when it is complete, then takes waiting scans. */
  public void drain(Out out) {
    for (PoseReply again : answerAgain) {
      out.answer(again);
    }
    answerAgain.clear();
    if (rewinding != null) {
      if (!rewoundEverywhere()) {
        return;
      }
      goBack(rewinding, out);
    }
    if (busy() && outcome != null && allLiveReady()) {
      if (checkpoints != null && !allCompleted()) {
        // a message of the step's reassignment was lost: a task kept or substituted particles
        // the resampler had moved; going back to the checkpoint keeps the result exact
        RewindMessage r = new RewindMessage(session, step, snapshot.step() - 1,
            outcome.liveTasks());
        LOG.warn("session {}: step {} incomplete on tasks {}: back to checkpoint {}", session,
            step, incomplete(), r.toStep());
        goBack(r, out);
      } else {
        finishStep(out);
      }
    }
    while (!busy() && !pending.isEmpty()) {
      take(pending.poll(), out);
    }
  }

  private boolean allCompleted() {
    return ready.values().stream().allMatch(ReadyMessage::completed);
  }

  private List<Integer> incomplete() {
    return ready.values().stream().filter(r -> !r.completed()).map(ReadyMessage::taskId)
        .sorted().toList();
  }

  /** Whether every task the resampler still counts on has reported ready. */
  private boolean allLiveReady() {
    for (int t : outcome.liveTasks()) {
      if (!ready.containsKey(t)) {
        return false;
      }
    }
    return true;
  }

  private void take(ScanFrame frame, Out out) {
    if (checkpoints != null) {
      takenSinceSnapshot.add(frame);
    }
    int index = nextReadingIndex++;
    LaserReading reading = frame.reading();
    out.odometry(session, index, frame.sequence(), reading);
    if (!gate.accept(reading)) {
      events.count("gated");
      Pose2D since = reading.odometry().ominus(lastBestOdometry);
      answer(new PoseReply(session, lastStep, frame.sequence(), lastBest.oplus(since),
          lastCovariance, List.of()), out);
      return;
    }
    events.count("processed");
    Pose2D previous = previousOdometry == null ? reading.odometry() : previousOdometry;
    current = frame;
    dispatchedAt = System.nanoTime();
    out.reading(new ReadingMessage(session, step, index, reading, previous, gate.motionNoise()));
  }

  private void finishStep(Out out) {
    double totalMs = (System.nanoTime() - dispatchedAt) / 1e6;
    List<Timing> timings = new ArrayList<>();
    timings.add(new Timing("total_ms", totalMs));
    timings.addAll(outcome.timings());
    double exchangeMax = 0;
    long bytes = 0;
    for (ReadyMessage r : ready.values()) {
      exchangeMax = Math.max(exchangeMax, r.exchangeMs());
      bytes += r.bytesSent();
    }
    timings.add(new Timing("transfer_ms", exchangeMax));
    timings.add(new Timing("bytes_moved", bytes));
    double computeMax = value(outcome.timings(), "compute_max_ms");
    double resampleMs = value(outcome.timings(), "resample_ms");
    timings.add(new Timing("io_ms", Math.max(0, totalMs - computeMax - resampleMs)));
    if (checkpoints != null && checkpoints.isCheckpoint(step)) {
      // every task wrote its part before its ready, the resampler before its outcome
      long c0 = System.nanoTime();
      long stored = checkpoints.complete(session, step);
      timings.add(new Timing("checkpoint_ms", (System.nanoTime() - c0) / 1e6));
      timings.add(new Timing("checkpoint_bytes", stored));
      checkpointed = true;
    }
    completeStep(new PoseReply(session, step, current.sequence(), outcome.bestPose(),
        outcome.covariance(), timings), out);
  }

  private static double value(List<Timing> timings, String name) {
    for (Timing t : timings) {
      if (t.name().equals(name)) {
        return t.millis();
      }
    }
    return 0;
  }

  /** The step in flight is over (finished or abandoned): answer it and move on. */
  private void completeStep(PoseReply reply, Out out) {
    answer(reply, out);
    lastBest = reply.pose();
    lastBestOdometry = current.reading().odometry();
    lastCovariance = reply.covariance();
    lastStep = step;
    previousOdometry = current.reading().odometry();
    step++;
    current = null;
    outcome = null;
    ready.clear();
    if (checkpointed) {
      takeSnapshot();
      checkpointed = false;
    }
  }

  private void answer(PoseReply reply, Out out) {
    if (reply.sequence() > answeredThrough) {
      answeredThrough = reply.sequence();
      recentAnswers.put(reply.sequence(), reply);
      out.answer(reply);
    }
  }

  /**
   * A step that is not complete within three step timeouts is abandoned: answered with what is
   * known (the resampler's outcome, or the last pose composed with the odometry), and the next
   * scan is taken; late messages of the abandoned step are then stale and discarded. (Three:
   * the resampler gives up on a silent task after one, the tasks on the assignment after two;
   * a step that loses a task still completes.)
   */
  public void checkTimeout(long nowNanos, int scanMatchers, Out out) {
    if (rewinding != null) {
      if (nowNanos - rewindingSince > 3 * stepTimeout.toNanos()) {
        LOG.warn("session {}: only tasks {} confirmed the rewind; going back all the same",
            session, rewound);
        goBack(rewinding, out);
      }
      return;
    }
    if (!busy()) {
      return;
    }
    double waitedMs = (nowNanos - dispatchedAt) / 1e6;
    if (waitedMs < 3 * stepTimeout.toMillis()) {
      return;
    }
    events.count("abandoned");
    LOG.warn("session {}: step {} abandoned after {} ms: {} of {} tasks ready, outcome {}",
        session, step, (long) waitedMs, ready.size(), scanMatchers,
        outcome == null ? "missing" : "present");
    Pose2D pose;
    double[] covariance;
    if (outcome != null) {
      pose = outcome.bestPose();
      covariance = outcome.covariance();
    } else if (lastBest != null) {
      pose = lastBest.oplus(current.reading().odometry().ominus(lastBestOdometry));
      covariance = lastCovariance;
    } else {
      pose = current.reading().odometry();
      covariance = new double[9];
    }
    completeStep(new PoseReply(session, step, current.sequence(), pose, covariance,
        List.of(new Timing("abandoned", 1))), out);
  }
}
