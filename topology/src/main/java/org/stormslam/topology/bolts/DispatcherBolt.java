package org.stormslam.topology.bolts;

import java.util.ArrayDeque;
import java.util.ArrayList;
import java.util.Deque;
import java.util.HashMap;
import java.util.List;
import java.util.Map;
import org.apache.storm.Config;
import org.apache.storm.task.OutputCollector;
import org.apache.storm.task.TopologyContext;
import org.apache.storm.topology.OutputFieldsDeclarer;
import org.apache.storm.topology.base.BaseRichBolt;
import org.apache.storm.tuple.Fields;
import org.apache.storm.tuple.Tuple;
import org.apache.storm.tuple.Values;
import org.apache.storm.utils.TupleUtils;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.core.filter.UpdateGate;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.wire.PoseReply;
import org.stormslam.core.wire.PoseReply.Timing;
import org.stormslam.core.wire.ScanFrame;
import org.stormslam.core.wire.WireCodec;
import org.stormslam.core.wire.WireFormatException;
import org.stormslam.topology.SlamTopology;
import org.stormslam.topology.Streams;
import org.stormslam.topology.TopologySettings;
import org.stormslam.topology.messages.ReadingMessage;
import org.stormslam.topology.messages.ReadyMessage;
import org.stormslam.topology.messages.StepOutcome;
import org.stormslam.topology.spout.LaserScanSpout;

/**
 * Decodes and validates scans, applies the update gate, broadcasts each processed reading to
 * every ScanMatcher task and waits until all of them are ready and the resampler has reported
 * the step; only then does it take the next scan. Scans that arrive meanwhile wait in order
 * (lossless) or, in real-time mode, only the latest waits and the others are dropped (counted).
 *
 * <p>Every scan it consumes in lossless mode is answered with a pose reply: processed ones with
 * the step's best pose and timing trace, gated ones with the last best pose composed with the
 * odometry since (the gateway's window needs an answer to every scan).
 */
public final class DispatcherBolt extends BaseRichBolt {

  private static final Logger LOG = LoggerFactory.getLogger(DispatcherBolt.class);

  private transient OutputCollector collector;
  private transient TopologySettings settings;
  private transient int scanMatchers;
  private transient SessionState state;
  private transient Counters counters;

  @Override
  public void prepare(Map<String, Object> conf, TopologyContext context, OutputCollector out) {
    this.collector = out;
    this.settings = TopologySettings.fromStormConf(conf);
    this.scanMatchers = context.getComponentTasks(SlamTopology.SCAN_MATCHER).size();
    this.counters = new Counters(context, "dispatcher",
        "rejected", "dropped", "gated", "processed", "stale", "abandoned");
  }

  /** What the dispatcher knows of the session it serves. */
  private final class SessionState {
    final String session;
    final boolean realtime;
    final UpdateGate gate = new UpdateGate(settings.slam());
    final Deque<ScanFrame> pending = new ArrayDeque<>();
    LaserParams laser;
    long lastSequence = -1;
    int nextReadingIndex;
    long step;
    Pose2D previousOdometry;
    // the step in flight
    ScanFrame current;
    long dispatchedAt;
    final Map<Integer, ReadyMessage> ready = new HashMap<>();
    StepOutcome outcome;
    // the last step's answer, for composing gated scans' poses
    Pose2D lastBest;
    Pose2D lastBestOdometry;
    double[] lastCovariance;
    long lastStep;

    SessionState(String session, boolean realtime) {
      this.session = session;
      this.realtime = realtime;
    }

    boolean busy() {
      return current != null;
    }
  }

  @Override
  public void execute(Tuple t) {
    if (TupleUtils.isTick(t)) {
      checkTimeout();
    } else if (t.getSourceComponent().equals(SlamTopology.SPOUT)) {
      scan(t.getStringByField(LaserScanSpout.SESSION), t.getStringByField(LaserScanSpout.RATE),
          t.getBinaryByField(LaserScanSpout.FRAME));
    } else if (t.getSourceStreamId().equals(Streams.READY)) {
      ready((ReadyMessage) t.getValueByField(Streams.MESSAGE));
    } else if (t.getSourceStreamId().equals(Streams.OUTCOMES)) {
      outcome((StepOutcome) t.getValueByField(Streams.MESSAGE));
    }
    drain();
  }

  private void scan(String session, String rate, byte[] bytes) {
    ScanFrame frame;
    try {
      frame = WireCodec.decodeScan(bytes);
    } catch (WireFormatException e) {
      reject(session, "undecodable scan (" + e.kind() + "): " + e.getMessage());
      return;
    }
    if (!frame.session().equals(session)) {
      reject(session, "scan of session " + frame.session() + " on the queue of " + session);
      return;
    }
    if (state == null || !state.session.equals(session)) {
      if (state != null) {
        LOG.info("session {} ends after {} steps; serving {}", state.session, state.step, session);
      }
      state = new SessionState(session, !"lossless".equals(rate));
    }
    LaserParams laser = frame.reading().laser();
    if (state.laser == null) {
      state.laser = laser;
    } else if (state.laser.beamCount() != laser.beamCount()) {
      reject(session, "scan " + frame.sequence() + " has " + laser.beamCount()
          + " beams, the session's first had " + state.laser.beamCount());
      return;
    }
    if (frame.sequence() <= state.lastSequence) {
      counters.inc("stale");
      LOG.warn("session {}: scan {} again (or out of order after {}): discarded", session,
          frame.sequence(), state.lastSequence);
      return;
    }
    state.lastSequence = frame.sequence();
    if (state.realtime && state.busy() && !state.pending.isEmpty()) {
      state.pending.clear();
      counters.inc("dropped");
    }
    state.pending.add(frame);
  }

  private void reject(String session, String why) {
    counters.inc("rejected");
    LOG.warn("session {}: rejected: {}", session, why);
  }

  private void ready(ReadyMessage m) {
    if (!inFlight(m.session(), m.step())) {
      counters.inc("stale");
      return;
    }
    if (state.ready.putIfAbsent(m.taskId(), m) != null) {
      counters.inc("stale");
    }
  }

  private void outcome(StepOutcome m) {
    if (!inFlight(m.session(), m.step()) || state.outcome != null) {
      counters.inc("stale");
      return;
    }
    state.outcome = m;
  }

  private boolean inFlight(String session, long step) {
    return state != null && state.busy() && state.session.equals(session) && state.step == step;
  }

  /** Finishes the step in flight when it is complete, then takes waiting scans. */
  private void drain() {
    if (state == null) {
      return;
    }
    if (state.busy() && state.outcome != null && allLiveReady()) {
      finishStep();
    }
    while (!state.busy() && !state.pending.isEmpty()) {
      take(state.pending.poll());
    }
  }

  /** Whether every task the resampler still counts on has reported ready. */
  private boolean allLiveReady() {
    for (int t : state.outcome.liveTasks()) {
      if (!state.ready.containsKey(t)) {
        return false;
      }
    }
    return true;
  }

  private void take(ScanFrame frame) {
    int index = state.nextReadingIndex++;
    var reading = frame.reading();
    collector.emit(Streams.ODOMETRY, new Values(state.session, index, frame.sequence(),
        reading.stamp(), reading.odometry()));
    if (!state.gate.accept(reading)) {
      counters.inc("gated");
      Pose2D since = reading.odometry().ominus(state.lastBestOdometry);
      answer(new PoseReply(state.session, state.lastStep, frame.sequence(),
          state.lastBest.oplus(since), state.lastCovariance, List.of()));
      return;
    }
    counters.inc("processed");
    Pose2D previous = state.previousOdometry == null ? reading.odometry() : state.previousOdometry;
    ReadingMessage m = new ReadingMessage(state.session, state.step, index, reading, previous,
        state.gate.motionNoise());
    state.current = frame;
    state.dispatchedAt = System.nanoTime();
    collector.emit(Streams.READINGS, new Values(m));
  }

  private void finishStep() {
    ScanFrame frame = state.current;
    double totalMs = (System.nanoTime() - state.dispatchedAt) / 1e6;
    List<Timing> timings = new ArrayList<>();
    timings.add(new Timing("total_ms", totalMs));
    timings.addAll(state.outcome.timings());
    double exchangeMax = 0;
    long bytes = 0;
    for (ReadyMessage r : state.ready.values()) {
      exchangeMax = Math.max(exchangeMax, r.exchangeMs());
      bytes += r.bytesSent();
    }
    timings.add(new Timing("transfer_ms", exchangeMax));
    timings.add(new Timing("bytes_moved", bytes));
    double computeMax = value(state.outcome.timings(), "compute_max_ms");
    double resampleMs = value(state.outcome.timings(), "resample_ms");
    timings.add(new Timing("io_ms", Math.max(0, totalMs - computeMax - resampleMs)));
    PoseReply reply = new PoseReply(state.session, state.step, frame.sequence(),
        state.outcome.bestPose(), state.outcome.covariance(), timings);
    completeStep(frame, reply);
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
  private void completeStep(ScanFrame frame, PoseReply reply) {
    answer(reply);
    state.lastBest = reply.pose();
    state.lastBestOdometry = frame.reading().odometry();
    state.lastCovariance = reply.covariance();
    state.lastStep = state.step;
    state.previousOdometry = frame.reading().odometry();
    state.step++;
    state.current = null;
    state.outcome = null;
    state.ready.clear();
  }

  private void answer(PoseReply reply) {
    collector.emit(Streams.POSES, new Values(reply));
  }

  /**
   * A step that is not complete within three step timeouts is abandoned: answered with what is
   * known (the resampler's outcome, or the last pose composed with the odometry), and the next
   * scan is taken; late messages of the abandoned step are then stale and discarded. (Three:
   * the resampler gives up on a silent task after one, the tasks on the assignment after two;
   * a step that loses a task still completes.)
   */
  private void checkTimeout() {
    if (state == null || !state.busy()) {
      return;
    }
    double waitedMs = (System.nanoTime() - state.dispatchedAt) / 1e6;
    if (waitedMs < 3 * settings.stepTimeout().toMillis()) {
      return;
    }
    counters.inc("abandoned");
    LOG.warn("session {}: step {} abandoned after {} ms: {} of {} tasks ready, outcome {}",
        state.session, state.step, (long) waitedMs, state.ready.size(), scanMatchers,
        state.outcome == null ? "missing" : "present");
    ScanFrame frame = state.current;
    Pose2D pose;
    double[] covariance;
    if (state.outcome != null) {
      pose = state.outcome.bestPose();
      covariance = state.outcome.covariance();
    } else if (state.lastBest != null) {
      pose = state.lastBest.oplus(frame.reading().odometry().ominus(state.lastBestOdometry));
      covariance = state.lastCovariance;
    } else {
      pose = frame.reading().odometry();
      covariance = new double[9];
    }
    completeStep(frame, new PoseReply(state.session, state.step, frame.sequence(), pose,
        covariance, List.of(new Timing("abandoned", 1))));
  }

  @Override
  public Map<String, Object> getComponentConfiguration() {
    return Map.of(Config.TOPOLOGY_TICK_TUPLE_FREQ_SECS, 1);
  }

  @Override
  public void declareOutputFields(OutputFieldsDeclarer d) {
    d.declareStream(Streams.READINGS, new Fields(Streams.MESSAGE));
    d.declareStream(Streams.ODOMETRY,
        new Fields("session", "readingIndex", "sequence", "stamp", "odometry"));
    d.declareStream(Streams.POSES, new Fields(Streams.MESSAGE));
  }
}
