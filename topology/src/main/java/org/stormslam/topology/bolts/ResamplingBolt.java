package org.stormslam.topology.bolts;

import java.util.Map;
import java.util.Optional;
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
import org.stormslam.topology.broker.TransportException;
import org.stormslam.topology.checkpoint.Checkpoints;
import org.stormslam.topology.ids.Components;
import org.stormslam.topology.ids.Streams;
import org.stormslam.topology.messages.RewindMessage;
import org.stormslam.topology.messages.TaskStepReport;
import org.stormslam.topology.settings.TopologySettings;
import org.stormslam.topology.step.ResamplerSession;
import org.stormslam.topology.transport.ParticleTransport;
import org.stormslam.topology.transport.ParticleTransports;

/**
 * Gathers every task's particle values of a step and does the serial part of the filter
 * ({@link ResamplerSession}: the core's FilterStep, the Hungarian reassignment, the trajectory
 * tree); emits the step's outcome to the dispatcher and the best path to the map builder. A
 * tick a second checks the step timeout.
 */
public final class ResamplingBolt extends BaseRichBolt {

  private static final Logger LOG = LoggerFactory.getLogger(ResamplingBolt.class);

  private transient OutputCollector collector;
  private transient TopologySettings settings;
  private transient int taskCount;
  private transient ParticleTransport.Opener transports;
  private transient Counters counters;
  private transient Checkpoints checkpoints;
  private transient SessionStates<ResamplerSession> sessions;
  private transient RestartFault restartFault;

  @Override
  public void prepare(Map<String, Object> conf, TopologyContext context, OutputCollector out) {
    this.collector = out;
    this.settings = TopologySettings.fromStormConf(conf);
    this.taskCount = context.getComponentTasks(Components.SCAN_MATCHER).size();
    this.transports = ParticleTransports.opener(conf, settings.amqpUrl(), -1);
    this.counters = new Counters(context, "resampler", "stale", "invalid", "resamplings",
        "broker_errors", "tasks_lost", "rewinds", "checkpoint_errors");
    this.checkpoints = Checkpoints.fromStormConf(conf);
    this.restartFault = RestartFault.of(conf, "resampler");
    // closing a session frees its queues; ending it (the spout's word) also its checkpoints
    this.sessions = new SessionStates<>(conf, "resampler", ResamplerSession::close);
  }

  @Override
  public void execute(Tuple t) {
    if (TupleUtils.isTick(t)) {
      long now = System.nanoTime();
      for (ResamplerSession session : sessions.all()) {
        emit(session.checkTimeout(now));
      }
      return;
    }
    if (t.getSourceStreamId().equals(Streams.REWINDS)) {
      RewindMessage r = (RewindMessage) t.getValueByField(Streams.MESSAGE);
      ResamplerSession session = sessions.get(r.session());
      if (session == null && checkpoints != null && checkpoints.hasSession(r.session())) {
        // a resampler that lost the session (its worker was restarted) takes it up again
        // from the checkpoint the rewind names
        session = startSession(r.session());
      }
      if (session == null) {
        counters.inc("stale");
        return;
      }
      session.rewind(r);
      return;
    }
    if (t.getSourceStreamId().equals(Streams.ENDS)) {
      ResamplerSession session = sessions.get(t.getString(0));
      if (session != null) {
        // the tasks have the same word: nothing of the session is used any more
        sessions.lose(session.id());
        session.end();
      }
      return;
    }
    TaskStepReport r = (TaskStepReport) t.getValueByField(Streams.MESSAGE);
    ResamplerSession session = sessions.get(r.session());
    if (session != null && restartFault.due(r.step())) {
      LOG.warn("fault injection: state of session {} lost at step {}", session.id(), r.step());
      sessions.end(session.id());
      session = null;
    }
    if (session == null) {
      session = r.step() == 0 ? startSession(r.session()) : null;
      if (session == null) {
        counters.inc("stale");
        return;
      }
    }
    emit(session.offer(r));
  }

  private void emit(Optional<? extends ResamplerSession.StepEnd> end) {
    end.ifPresent(e -> {
      if (e instanceof ResamplerSession.Completed c) {
        collector.emit(Streams.OUTCOMES, new Values(c.outcome()));
        collector.emit(Streams.PATHS, new Values(c.path()));
      } else if (e instanceof ResamplerSession.Rewound r) {
        collector.emit(Streams.REWINDS, new Values(r.rewind()));
      }
    });
  }

  /** The session's resampler, opened; null when it cannot be. */
  private ResamplerSession startSession(String id) {
    try {
      ResamplerSession session = ResamplerSession.open(id, taskCount, settings.slam(), transports,
          settings.stepTimeout(), counters::inc, checkpoints);
      sessions.put(id, session);
      return session;
    } catch (TransportException e) {
      counters.inc("broker_errors");
      LOG.error("cannot serve session {}: {}", id, e.getMessage());
      return null;
    }
  }

  @Override
  public void cleanup() {
    sessions.closeAll();
  }

  @Override
  public Map<String, Object> getComponentConfiguration() {
    return Map.of(Config.TOPOLOGY_TICK_TUPLE_FREQ_SECS, 1);
  }

  @Override
  public void declareOutputFields(OutputFieldsDeclarer d) {
    d.declareStream(Streams.OUTCOMES, new Fields(Streams.MESSAGE));
    d.declareStream(Streams.PATHS, new Fields(Streams.MESSAGE));
    d.declareStream(Streams.REWINDS, new Fields(Streams.MESSAGE));
  }
}
