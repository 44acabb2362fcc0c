package org.stormslam.topology.bolts;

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
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.wire.PoseReply;
import org.stormslam.core.wire.ScanFrame;
import org.stormslam.core.wire.ScanRefusal;
import org.stormslam.core.wire.WireCodec;
import org.stormslam.core.wire.WireFormatException;
import org.stormslam.topology.checkpoint.CheckpointException;
import org.stormslam.topology.checkpoint.Checkpoints;
import org.stormslam.topology.ids.Components;
import org.stormslam.topology.ids.Streams;
import org.stormslam.topology.messages.ReadingMessage;
import org.stormslam.topology.messages.ReadyMessage;
import org.stormslam.topology.messages.RejoinMessage;
import org.stormslam.topology.messages.RewindMessage;
import org.stormslam.topology.messages.SessionMessage;
import org.stormslam.topology.messages.StepOutcome;
import org.stormslam.topology.settings.TopologySettings;
import org.stormslam.topology.spout.LaserScanSpout;
import org.stormslam.topology.step.DispatchSession;
import org.stormslam.topology.step.ScanRate;

/**
 * Decodes the gateway's scans and hands them to the session's {@link DispatchSession} (gate,
 * broadcast to every ScanMatcher task, wait for all ready + the resampler's outcome, answer);
 * a tick a second checks the step timeouts. Each session has its own: the first scan of a
 * session starts it — or, when the session has begun without this bolt (its worker was
 * restarted), resumes it from the checkpoint store — and the spout's word that it is over ends
 * it.
 */
public final class DispatcherBolt extends BaseRichBolt implements DispatchSession.Out {

  private static final Logger LOG = LoggerFactory.getLogger(DispatcherBolt.class);

  /**
   * The most scans a second one session may send (the topology setting {@code
   * stormslam.session.max.scan.rate}, default 2000: a 40 Hz laser 50 times over; the gateway's
   * {@code --rate max} sends ~700 a second here); the ones beyond are refused.
   */
  public static final String KEY_MAX_SCAN_RATE = "stormslam.session.max.scan.rate";
  public static final int DEFAULT_MAX_SCAN_RATE = 2000;

  private transient OutputCollector collector;
  private transient TopologySettings settings;
  private transient int scanMatchers;
  private transient SessionStates<DispatchSession> sessions;
  private transient double maxScanRate;
  private transient Counters counters;
  private transient Checkpoints checkpoints;
  private transient RestartFault restartFault;

  @Override
  public void prepare(Map<String, Object> conf, TopologyContext context, OutputCollector out) {
    this.collector = out;
    this.settings = TopologySettings.fromStormConf(conf);
    this.scanMatchers = context.getComponentTasks(Components.SCAN_MATCHER).size();
    this.counters = new Counters(context, "dispatcher",
        "rejected", "dropped", "gated", "processed", "stale", "answered_again", "abandoned",
        "rewinds", "resumed", "rejoins", "checkpoint_errors");
    this.checkpoints = Checkpoints.fromStormConf(conf);
    this.restartFault = RestartFault.of(conf, "dispatcher");
    this.sessions = new SessionStates<>(conf, "dispatcher", state -> { });
    this.maxScanRate = ((Number) conf.getOrDefault(KEY_MAX_SCAN_RATE, DEFAULT_MAX_SCAN_RATE))
        .doubleValue();
  }

  @Override
  public void execute(Tuple t) {
    if (TupleUtils.isTick(t)) {
      long now = System.nanoTime();
      for (DispatchSession state : sessions.all()) {
        state.checkTimeout(now, this);
        state.drain(this);
      }
      return;
    }
    if (t.getSourceComponent().equals(Components.SPOUT)) {
      if (t.getSourceStreamId().equals(Streams.ENDS)) {
        DispatchSession ended = sessions.get(t.getString(0));
        if (ended != null) {
          LOG.info("session {} ends after {} steps", ended.session(), ended.steps());
          sessions.end(ended.session());
        }
        return;
      }
      DispatchSession state = scan(t.getStringByField(LaserScanSpout.SESSION),
          t.getStringByField(LaserScanSpout.RATE), t.getBinaryByField(LaserScanSpout.FRAME));
      if (state != null) {
        state.drain(this);
      }
      return;
    }
    SessionMessage m = (SessionMessage) t.getValueByField(Streams.MESSAGE);
    DispatchSession state = sessions.get(m.session());
    if (state == null) {
      counters.inc("stale");
      return;
    }
    if (m instanceof ReadyMessage r) {
      state.ready(r);
    } else if (m instanceof StepOutcome o) {
      state.outcome(o);
    } else if (m instanceof RewindMessage r) {
      state.rewind(r);
    } else if (m instanceof RejoinMessage r) {
      state.rejoin(r);
    }
    state.drain(this);
  }

  /** Takes a scan into its session's state (started or resumed here); that state, or null. */
  private DispatchSession scan(String session, String rate, byte[] bytes) {
    ScanFrame frame;
    try {
      frame = WireCodec.decodeScan(bytes);
    } catch (WireFormatException e) {
      reject(session, "undecodable scan (" + e.kind() + "): " + e.getMessage());
      return null;
    }
    if (!frame.session().equals(session)) {
      reject(session, "scan of session " + frame.session() + " on the queue of " + session);
      return null;
    }
    DispatchSession state = sessions.get(session);
    if (state != null && restartFault.due(state.steps())) {
      LOG.warn("fault injection: state of session {} lost at step {}", state.session(),
          state.steps());
      sessions.lose(session);
      state = null;
    }
    if (state == null) {
      boolean realtime = !"lossless".equals(rate);
      if (checkpoints != null && checkpoints.hasSession(session)) {
        try {
          state = DispatchSession.resume(session, realtime, settings.slam(),
              settings.stepTimeout(), scanMatchers, counters::inc, checkpoints);
        } catch (CheckpointException e) {
          // the gateway sends its unanswered scans again: the next one tries again
          counters.inc("checkpoint_errors");
          LOG.error("session {}: cannot resume from the checkpoint store: {}", session,
              e.getMessage());
          return null;
        }
      } else {
        state = new DispatchSession(session, realtime, settings.slam(), settings.stepTimeout(),
            scanMatchers, counters::inc, checkpoints);
      }
      sessions.put(session, state.limitScanRate(new ScanRate(maxScanRate)));
    }
    state.scan(frame, System.nanoTime());
    return state;
  }

  private void reject(String session, String why) {
    counters.inc("rejected");
    LOG.warn("session {}: rejected: {}", session, why);
  }

  @Override
  public void odometry(
      String session, int readingIndex, long sequence, LaserReading reading, boolean processed) {
    // the scan of a reading not processed, for the map builder to match on the map; a processed
    // one reaches it on the readings stream
    LaserReading between = processed || settings.slam().matchBetweenSigma() == 0 ? null : reading;
    collector.emit(Streams.ODOMETRY, new Values(
        session, readingIndex, sequence, reading.stamp(), reading.odometry(), between));
  }

  @Override
  public void reading(ReadingMessage m) {
    collector.emit(Streams.READINGS, new Values(m));
  }

  @Override
  public void answer(PoseReply reply) {
    collector.emit(Streams.POSES, new Values(reply));
  }

  @Override
  public void refuse(ScanRefusal refusal) {
    collector.emit(Streams.POSES, new Values(refusal));
  }

  @Override
  public void rewind(RewindMessage r) {
    collector.emit(Streams.REWINDS, new Values(r));
  }

  @Override
  public Map<String, Object> getComponentConfiguration() {
    return Map.of(Config.TOPOLOGY_TICK_TUPLE_FREQ_SECS, 1);
  }

  @Override
  public void declareOutputFields(OutputFieldsDeclarer d) {
    d.declareStream(Streams.READINGS, new Fields(Streams.MESSAGE));
    d.declareStream(Streams.ODOMETRY,
        new Fields("session", "readingIndex", "sequence", "stamp", "odometry", "between"));
    d.declareStream(Streams.POSES, new Fields(Streams.MESSAGE));
    d.declareStream(Streams.REWINDS, new Fields(Streams.MESSAGE));
  }
}
