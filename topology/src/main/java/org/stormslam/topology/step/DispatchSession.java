package org.stormslam.topology.step;

import com.esotericsoftware.kryo.Kryo;
import java.time.Duration;
import java.util.ArrayDeque;
import java.util.ArrayList;
import java.util.Collections;
import java.util.Deque;
import java.util.HashMap;
import java.util.HashSet;
import java.util.LinkedHashMap;
import java.util.List;
import java.util.Map;
import java.util.Optional;
import java.util.Set;
import java.util.TreeSet;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.MapExtent;
import org.stormslam.core.filter.OdometryPairing;
import org.stormslam.core.filter.UpdateGate;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.wire.PoseReply.Timing;
import org.stormslam.core.wire.PoseReply;
import org.stormslam.core.wire.ScanFrame;
import org.stormslam.core.wire.ScanRefusal;
import org.stormslam.core.wire.ScanRefusal.Reason;
import org.stormslam.topology.checkpoint.Checkpoints.TakenScan;
import org.stormslam.topology.checkpoint.Checkpoints;
import org.stormslam.topology.kryo.SlamKryo;
import org.stormslam.topology.messages.ReadingMessage;
import org.stormslam.topology.messages.ReadyMessage;
import org.stormslam.topology.messages.RejoinMessage;
import org.stormslam.topology.messages.RewindMessage;
import org.stormslam.topology.messages.StepOutcome;

/**
 * The dispatcher's side of one session: validates its scans, applies the update gate, starts a
 * step for each processed reading and finishes it when every live task is ready and the
 * resampler has reported; only then does it take the next scan. Scans that arrive meanwhile
 * wait in order (lossless) or, in real-time mode, go through the gate at once: those it
 * rejects are answered at once, of those it selects only the newest waits (the older ones are
 * dropped, counted, their motion noise added to the newest's) — so that under overload the
 * filter processes as many of the readings the gate selects as the tasks can.
 *
 * <p>Every scan it takes in lossless mode is answered with a pose reply: processed ones with
 * the step's best pose and timing trace, gated ones with the last best pose composed with the
 * odometry since (the gateway's window needs an answer to every scan).
 *
 * <p>With checkpoints it logs every scan it takes, keeps its own state with each checkpoint
 * ({@link DispatchSnapshot}), and decides the rewinds that are not the resampler's: a step whose
 * reassignment was incomplete, a step past its deadline, a participant that asked to be taken
 * in again ({@link #rejoin}), and its own restart ({@link #resume}).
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
    /**
     * Every reading taken, processed or not (the map builder composes odometry with it, and
     * matches the scans of those not processed on the map).
     */
    void odometry(
        String session, int readingIndex, long sequence, LaserReading reading, boolean processed);

    /** A processed reading for every ScanMatcher task. */
    void reading(ReadingMessage m);

    /** The answer to one scan. */
    void answer(PoseReply reply);

    /** The answer to a scan that breaks a per-session limit: it is not taken. */
    void refuse(ScanRefusal refusal);

    /**
     * Every participant goes back to a checkpoint; sent to every ScanMatcher task before the
     * readings done again (which follow it in order).
     */
    void rewind(RewindMessage r);
  }

  /** How often a step may pass its deadline and be done again before it is abandoned. */
  private static final int DEADLINE_REWINDS = 3;

  private final String session;
  private final boolean realtime;
  private final SlamConfig config;
  private final Duration stepTimeout;
  private final StepEvents events;
  private final Checkpoints checkpoints;
  private final int taskCount;
  private final Kryo kryo = SlamKryo.create();
  private OdometryPairing pairing;
  private UpdateGate gate;
  /** The state after the last complete checkpoint (or at the start); the scans taken since. */
  private DispatchSnapshot snapshot;
  private final List<ScanFrame> takenSinceSnapshot = new ArrayList<>();
  /** The highest reading index in the session's log of scans. */
  private int loggedThrough = -1;
  /** A rewind this dispatcher decided: sent, and gone back to, before the next scan is taken. */
  private RewindMessage goBackNow;
  /** Who asked to be taken in again at the next checkpoint. */
  private final Set<String> rejoining = new TreeSet<>();
  /** The step last given up at its deadline, and how often. */
  private long deadlineStep = -1;
  private int deadlineRewinds;
  /** Since the first rewind of a recovery (0: none under way), and the scans taken again. */
  private long recoveringSince;
  private int replayed;
  /**
   * The highest sequence taken, and those taken but not answered yet (the step in flight, the
   * waiting one in real time, and the aborted ones of a rewind): a scan taken again after a rewind
   * is not answered twice. (In real time, scans the gate rejects are answered while an earlier
   * selected one waits: answers are not in sequence order.)
   */
  private long highestTaken = -1;
  private final Set<Long> unanswered = new HashSet<>();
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
  /**
   * Refusals to send. Nothing else is kept of a refused scan: sent again, it is refused again
   * (the limits depend only on the scan, the configuration and the session's first scan — and,
   * for the scan rate, on when it arrives).
   */
  private final List<ScanRefusal> refusals = new ArrayList<>();
  /** The rewind under way: waiting for every live task to have gone back. */
  private RewindMessage rewinding;
  private long rewindingSince;
  private final Set<Integer> rewound = new HashSet<>();
  private final Deque<ScanFrame> pending = new ArrayDeque<>();
  /** Real time: the newest gate-selected scan waiting for the step in flight, or null. */
  private Selected waiting;
  private LaserParams laser;
  /** The session's scan-rate limit, or null: none. */
  private ScanRate rate;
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
   * @param taskCount the ScanMatcher tasks of the topology: a rewind this dispatcher decides
   *     takes them all in
   * @param checkpoints the session's checkpoints (this session marks each one complete when
   *     its step is over, and keeps the scans since the last for a rewind); null: none
   */
  public DispatchSession(String session, boolean realtime, SlamConfig config,
      Duration stepTimeout, int taskCount, StepEvents events, Checkpoints checkpoints) {
    this.session = session;
    this.realtime = realtime;
    this.config = config;
    this.stepTimeout = stepTimeout;
    this.taskCount = taskCount;
    this.events = events;
    this.checkpoints = checkpoints;
    this.pairing = new OdometryPairing(config);
    this.gate = new UpdateGate(config);
    if (checkpoints != null) {
      takeSnapshot();
    }
  }

  /**
   * The session as the store has it, for a dispatcher that lost it (its worker was restarted):
   * its state at the last complete checkpoint and the scans it took since, taken again after a
   * rewind of every task to that checkpoint (the first thing it sends). Scans it had received
   * but not taken are lost with the worker: the gateway sends its unanswered scans again.
   */
  public static DispatchSession resume(String session, boolean realtime, SlamConfig config,
      Duration stepTimeout, int taskCount, StepEvents events, Checkpoints checkpoints) {
    DispatchSession d = new DispatchSession(session, realtime, config, stepTimeout, taskCount,
        events, checkpoints);
    long last = checkpoints.lastComplete(session);
    if (last != Checkpoints.START) {
      d.snapshot = DispatchSnapshot.decode(d.kryo,
          checkpoints.store().get(session, Checkpoints.dispatcherKey(last)), config);
    }
    d.laser = d.snapshot.laser();
    // the scans taken since the checkpoint are answered again (the gateway ignores an answer
    // it has): the restarted dispatcher does not know which answers reached it
    d.highestTaken = d.snapshot.answeredThrough();
    d.lastSequence = d.highestTaken;
    int next = d.snapshot.nextReadingIndex();
    for (TakenScan s : checkpoints.scansFrom(session, Math.max(0, next - 1))) {
      if (s.index() < next) {
        // The scan the snapshot took last: the snapshot is stored before its answer goes out.
        // A gateway that did not get that answer sends the scan again: it is answered again,
        // not taken again (the filter would see it twice and the scan log hold it twice).
        d.lastSequence = Math.max(d.lastSequence, s.sequence());
        d.recentAnswers.put(s.sequence(), d.answerFromSnapshot(s));
        continue;
      }
      d.takenSinceSnapshot.add(new ScanFrame(session, s.sequence(), s.reading()));
      d.lastSequence = Math.max(d.lastSequence, s.sequence());
      d.loggedThrough = s.index();
      d.laser = d.laser == null ? s.reading().laser() : d.laser;
    }
    d.loggedThrough = Math.max(d.loggedThrough, d.snapshot.nextReadingIndex() - 1);
    d.goBackNow = new RewindMessage(session, d.snapshot.step(), last,
        RewindMessage.allTasks(taskCount));
    events.count("resumed");
    LOG.warn("session {}: resumed from checkpoint {} (step {}): every task goes back to it, "
        + "{} scans taken again", session, last, d.snapshot.step(), d.takenSinceSnapshot.size());
    return d;
  }

  /** The answer to taken scan {@code s} as the snapshot's state gives it (as for a gated scan). */
  private PoseReply answerFromSnapshot(TakenScan s) {
    // the odometry the gate saw last is that scan's, paired (the log keeps scans as sent)
    Pose2D since = snapshot.gate().state().lastOdometry().ominus(snapshot.lastBestOdometry());
    return new PoseReply(session, snapshot.lastStep(), s.sequence(),
        snapshot.lastBest().oplus(since), snapshot.lastCovariance(), List.of());
  }

  private void takeSnapshot() {
    snapshot = new DispatchSnapshot(pairing.copy(), gate.copy(), nextReadingIndex, step,
        previousOdometry, lastBest, lastBestOdometry, lastCovariance, lastStep,
        unanswered.isEmpty() ? highestTaken : Collections.min(unanswered) - 1, laser);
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

  /** Refuses the scans that arrive faster than {@code rate} allows (a per-session limit). */
  public DispatchSession limitScanRate(ScanRate rate) {
    this.rate = rate;
    return this;
  }

  /** {@link #scan(ScanFrame, long)} now. */
  public void scan(ScanFrame frame) {
    scan(frame, System.nanoTime());
  }

  /**
   * A decoded scan of this session, arrived at {@code nowNanos}; one that breaks a per-session
   * limit is refused (answered with a {@link ScanRefusal}, counted), a repeated one answered
   * again or discarded.
   */
  public void scan(ScanFrame frame, long nowNanos) {
    if (rate != null && !rate.admit(nowNanos)) {
      refuse(frame, Reason.SCAN_RATE, "the session sends more than " + (long) rate.perSecond()
          + " scans a second (the topology's --max-scan-rate)");
      return;
    }
    LaserParams l = frame.reading().laser();
    if (laser == null) {
      laser = l;
    } else if (laser.beamCount() != l.beamCount()) {
      refuse(frame, Reason.BEAM_COUNT, "the scan has " + l.beamCount()
          + " beams, the session's first had " + laser.beamCount());
      return;
    }
    Optional<String> outside = MapExtent.refusal(config, frame.reading());
    if (outside.isPresent()) {
      refuse(frame, Reason.MAP_EXTENT, outside.get());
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
    pending.add(frame);
  }

  /** Counts and logs a scan that cannot be taken, and tells the gateway why. */
  private void refuse(ScanFrame frame, Reason reason, String why) {
    events.count("rejected");
    LOG.warn("session {}: rejected scan {} ({}): {}", session, frame.sequence(),
        reason.wireName(), why);
    refusals.add(ScanRefusal.of(session, frame.sequence(), reason, why));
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

  /**
   * A participant lost its state of the session (its worker was restarted) and asks to be taken
   * in again: at the next complete checkpoint every task goes back to it (no step is done
   * again), the restarted ones restore their share, the resampler sends the whole best path.
   */
  public void rejoin(RejoinMessage m) {
    if (!m.session().equals(session) || checkpoints == null) {
      events.count("stale");
      LOG.warn("session {}: {} asks to rejoin session {}: {}", session, m.participant(),
          m.session(), checkpoints == null ? "no checkpoints to restore from" : "not served");
      return;
    }
    if (rejoining.add(m.participant())) {
      LOG.warn("session {}: {} lost its state: taken in again at the next checkpoint", session,
          m.participant());
    }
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
    if (recoveringSince == 0) {
      recoveringSince = System.nanoTime();
    }
    replayed += takenSinceSnapshot.size();
    pairing = snapshot.pairing().copy();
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
    waiting = null; // among the scans taken again
    current = null;
    outcome = null;
    ready.clear();
    rewinding = null;
    // whoever this rewind takes in has rejoined; the map builder has, by any (the resampler sends
    // the whole best path after going back)
    for (int t : r.liveTasks()) {
      rejoining.remove(RejoinMessage.scanMatcher(t));
    }
    rejoining.remove(RejoinMessage.MAP_BUILDER);
  }

  /** Finishes the step in flight when it is complete, then takes waiting scans. */
  public void drain(Out out) {
    for (PoseReply again : answerAgain) {
      out.answer(again);
    }
    answerAgain.clear();
    for (ScanRefusal r : refusals) {
      out.refuse(r);
    }
    refusals.clear();
    goBackIfDecided(out);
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
    goBackIfDecided(out);
    while (!busy() && (waiting != null || !pending.isEmpty())) {
      if (waiting != null) {
        Selected w = waiting;
        waiting = null;
        dispatch(w, out);
      } else {
        take(pending.poll(), out);
      }
    }
    while (realtime && busy() && lastBest != null && !pending.isEmpty()) {
      Selected s = gate(pending.poll(), out);
      if (s != null && waiting != null) {
        events.count("dropped");
        unanswered.remove(waiting.frame().sequence()); // never to be answered
        s = s.after(waiting);
      }
      waiting = s == null ? waiting : s;
    }
  }

  /**
   * A gate-selected scan and the motion noise of the particles' move to it.
   */
  private record Selected(ScanFrame frame, int index, Pose2D noise) {

    /**
     * This one with a dropped earlier one's noise added: the particles move from the last
     * processed reading to this one at once, with the variances of both legs summed (as the
     * gate sums them over the readings it rejects).
     */
    Selected after(Selected dropped) {
      return new Selected(frame, index, new Pose2D(
          Math.hypot(noise.x(), dropped.noise().x()), Math.hypot(noise.y(), dropped.noise().y()),
          Math.hypot(noise.theta(), dropped.noise().theta())));
    }
  }

  private void goBackIfDecided(Out out) {
    if (goBackNow != null) {
      RewindMessage r = goBackNow;
      goBackNow = null;
      goBack(r, out);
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
    Selected s = gate(frame, out);
    if (s != null) {
      dispatch(s, out);
    }
  }

  /**
   * Takes {@code frame} through the odometry pairing and the update gate: a rejected scan is
   * answered (with the last best pose composed with the odometry since) and null returned; a
   * selected one is returned, with its odometry paired.
   */
  private Selected gate(ScanFrame frame, Out out) {
    if (frame.sequence() > highestTaken) {
      highestTaken = frame.sequence();
      unanswered.add(frame.sequence());
    }
    int index = nextReadingIndex++;
    LaserReading reading = pairing.pair(frame.reading());
    boolean processed = gate.accept(reading);
    if (checkpoints != null) {
      // as sent: taken again, it goes through the pairing again from the snapshot's
      takenSinceSnapshot.add(frame);
      if (index > loggedThrough) {
        // before anything is sent of it: a restarted dispatcher takes it again
        TakenScan taken = new TakenScan(index, frame.sequence(), processed, frame.reading());
        if (checkpoints.attempt("dispatcher", session, () -> checkpoints.log(session, taken))) {
          loggedThrough = index;
        } else {
          events.count("checkpoint_errors");
        }
      }
    }
    out.odometry(session, index, frame.sequence(), reading, processed);
    if (!processed) {
      events.count("gated");
      Pose2D since = reading.odometry().ominus(lastBestOdometry);
      answer(new PoseReply(session, lastStep, frame.sequence(), lastBest.oplus(since),
          lastCovariance, List.of()), out);
      return null;
    }
    return new Selected(new ScanFrame(session, frame.sequence(), reading), index,
        gate.motionNoise());
  }

  /** Starts the step of a gate-selected scan. */
  private void dispatch(Selected s, Out out) {
    events.count("processed");
    LaserReading reading = s.frame().reading();
    Pose2D previous = previousOdometry == null ? reading.odometry() : previousOdometry;
    current = s.frame();
    dispatchedAt = System.nanoTime();
    out.reading(new ReadingMessage(session, step, s.index(), reading, previous, s.noise()));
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
    if (recoveringSince != 0 && !answered(current.sequence())) {
      // the first new step after a recovery: how long it took, how much was done again
      timings.add(new Timing("recovery_ms", (System.nanoTime() - recoveringSince) / 1e6));
      timings.add(new Timing("replayed", replayed));
      recoveringSince = 0;
      replayed = 0;
    }
    long done = step;
    PoseReply reply = new PoseReply(session, step, current.sequence(), outcome.bestPose(),
        outcome.covariance(), timings);
    if (checkpoints != null && checkpoints.isCheckpoint(done)) {
      // every task wrote its part before its ready, the resampler before its outcome; this
      // session's own part (its state after the step) last, then the mark — unless the store
      // failed a part: then the checkpoint is not complete, and the last snapshot stays
      long c0 = System.nanoTime();
      int[] live = outcome.liveTasks();
      DispatchSnapshot previous = snapshot;
      List<ScanFrame> previousTaken = new ArrayList<>(takenSinceSnapshot);
      advance(reply);
      takeSnapshot();
      long[] stored = new long[1];
      boolean complete = checkpoints.attempt("dispatcher", session, () -> {
        checkpoints.store().put(session, Checkpoints.dispatcherKey(done), snapshot.encode(kryo));
        stored[0] = checkpoints.complete(session, done, live);
      });
      if (complete) {
        timings.add(new Timing("checkpoint_ms", (System.nanoTime() - c0) / 1e6));
        timings.add(new Timing("checkpoint_bytes", stored[0]));
      } else {
        events.count("checkpoint_errors");
        snapshot = previous;
        takenSinceSnapshot.addAll(0, previousTaken);
      }
      answer(new PoseReply(session, done, reply.sequence(), reply.pose(), reply.covariance(),
          timings), out);
      if (complete) {
        takeInRejoining(done);
      }
    } else {
      completeStep(reply, out);
    }
  }

  /** After checkpoint {@code done}: the participants that asked to rejoin are taken in. */
  private void takeInRejoining(long done) {
    if (rejoining.isEmpty()) {
      return;
    }
    LOG.warn("session {}: {} taken in again at checkpoint {}", session, rejoining, done);
    events.count("rejoins");
    goBackNow = new RewindMessage(session, step, done, RewindMessage.allTasks(taskCount));
  }

  private static double value(List<Timing> timings, String name) {
    for (Timing t : timings) {
      if (t.name().equals(name)) {
        return t.millis();
      }
    }
    return 0;
  }

  /** The step in flight is over (abandoned, or finished without a checkpoint): answer, move on. */
  private void completeStep(PoseReply reply, Out out) {
    advance(reply);
    answer(reply, out);
  }

  /** Past the step in flight, answered by {@code reply}. */
  private void advance(PoseReply reply) {
    gate.matched(reply.pose());
    lastBest = reply.pose();
    lastBestOdometry = current.reading().odometry();
    lastCovariance = reply.covariance();
    lastStep = step;
    previousOdometry = current.reading().odometry();
    step++;
    current = null;
    outcome = null;
    ready.clear();
  }

  private boolean answered(long sequence) {
    return sequence <= highestTaken && !unanswered.contains(sequence);
  }

  private void answer(PoseReply reply, Out out) {
    if (!answered(reply.sequence())) {
      unanswered.remove(reply.sequence());
      recentAnswers.put(reply.sequence(), reply);
      out.answer(reply);
    }
  }

  /**
   * A step that is not complete within three step timeouts (the resampler gives up on a silent
   * task after one, the tasks on the assignment after two: a step that loses a task still
   * completes) is past its deadline: something the step needed is gone (the resampler's worker,
   * the broker). With checkpoints every task goes back to the last one and the step is done
   * again — up to three times; then, as without checkpoints, it is abandoned: answered with what
   * is known (the resampler's outcome, or the last pose composed with the odometry), and the next
   * scan is taken; late messages of an abandoned step are stale and discarded.
   */
  public void checkTimeout(long nowNanos, Out out) {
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
    if (checkpoints != null && (step != deadlineStep || deadlineRewinds < DEADLINE_REWINDS)) {
      deadlineRewinds = step == deadlineStep ? deadlineRewinds + 1 : 1;
      deadlineStep = step;
      LOG.warn("session {}: step {} not complete after {} ms ({} of {} tasks ready, outcome {}):"
          + " every task goes back to checkpoint {}", session, step, (long) waitedMs,
          ready.size(), taskCount, outcome == null ? "missing" : "present",
          snapshot.step() - 1);
      goBack(new RewindMessage(session, step, snapshot.step() - 1,
          RewindMessage.allTasks(taskCount)), out);
      return;
    }
    events.count("abandoned");
    LOG.warn("session {}: step {} abandoned after {} ms: {} of {} tasks ready, outcome {}",
        session, step, (long) waitedMs, ready.size(), taskCount,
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
