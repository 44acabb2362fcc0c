package org.stormslam.topology.bolts;

import java.util.HashSet;
import java.util.Map;
import java.util.Set;
import org.apache.storm.task.OutputCollector;
import org.apache.storm.task.TopologyContext;
import org.apache.storm.topology.OutputFieldsDeclarer;
import org.apache.storm.topology.base.BaseRichBolt;
import org.apache.storm.tuple.Fields;
import org.apache.storm.tuple.Tuple;
import org.apache.storm.tuple.Values;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.core.filter.ParticleUpdater;
import org.stormslam.core.map.PatchIds;
import org.stormslam.topology.broker.TransportException;
import org.stormslam.topology.checkpoint.Checkpoints;
import org.stormslam.topology.ids.Streams;
import org.stormslam.topology.messages.ReadingMessage;
import org.stormslam.topology.messages.RejoinMessage;
import org.stormslam.topology.messages.RewindMessage;
import org.stormslam.topology.settings.TopologySettings;
import org.stormslam.topology.step.TaskPartition;
import org.stormslam.topology.transport.ParticleTransport;
import org.stormslam.topology.transport.ParticleTransports;

/**
 * One ScanMatcher task: owns a partition of the particles with their maps
 * ({@link TaskPartition}). Per reading it runs the particle updates, reports their values to
 * the resampler, takes part in the reassignment and reports ready to the dispatcher.
 *
 * <p>A task that finds itself outside a session that has begun (its worker was restarted, or
 * the resampler gave up on it) asks the dispatcher to be taken in again, and restores its share
 * from the checkpoint that the dispatcher's rewind names.
 */
public final class ScanMatcherBolt extends BaseRichBolt {

  private static final Logger LOG = LoggerFactory.getLogger(ScanMatcherBolt.class);

  /**
   * Fault injection, for tests and drills: {@code "T:S"} makes ScanMatcher task T stop
   * answering from step S on, as a hung or dead worker would.
   */
  public static final String SILENT_TASK = "stormslam.fault.silent.task";

  private transient OutputCollector collector;
  private transient TopologySettings settings;
  private transient int taskId;
  private transient int taskCount;
  private transient ParticleUpdater updater;
  private transient ParticleTransport.Opener transports;
  private transient Checkpoints checkpoints;
  private transient Counters counters;
  private transient SessionStates<TaskPartition> partitions;
  private transient long silentFromStep;
  private transient RestartFault restartFault;
  /** The sessions this task asked to rejoin (once each, until it is taken in). */
  private transient Set<String> rejoinAsked;

  @Override
  public void prepare(Map<String, Object> conf, TopologyContext context, OutputCollector out) {
    this.collector = out;
    this.settings = TopologySettings.fromStormConf(conf);
    this.taskId = context.getThisTaskIndex();
    this.taskCount = context.getComponentTasks(context.getThisComponentId()).size();
    // patch ids are unique across tasks: namespace 0 is the serial core's, task t uses t + 1
    this.updater = new ParticleUpdater(settings.slam(), new PatchIds(taskId + 1));
    this.transports = ParticleTransports.opener(conf, settings.amqpUrl(), taskId);
    this.checkpoints = Checkpoints.fromStormConf(conf);
    this.counters = new Counters(context, "scanmatcher." + taskId,
        "stale", "undecodable", "timeouts", "substituted", "restored", "rejoins",
        "checkpoint_errors");
    this.restartFault = RestartFault.of(conf, participant());
    this.partitions = new SessionStates<>(conf, "task " + taskId, TaskPartition::close);
    this.rejoinAsked = new HashSet<>();
    this.silentFromStep = Long.MAX_VALUE;
    if (conf.get(SILENT_TASK) instanceof String f && f.startsWith(taskId + ":")) {
      silentFromStep = Long.parseLong(f.substring(f.indexOf(':') + 1));
      LOG.warn("task {}: fault injection: silent from step {}", taskId, silentFromStep);
    }
  }

  @Override
  public void execute(Tuple t) {
    if (t.getSourceStreamId().equals(Streams.ENDS)) {
      partitions.end(t.getString(0));
      rejoinAsked.remove(t.getString(0));
      return;
    }
    if (t.getSourceStreamId().equals(Streams.REWINDS)) {
      rewind((RewindMessage) t.getValueByField(Streams.MESSAGE));
      return;
    }
    ReadingMessage m = (ReadingMessage) t.getValueByField(Streams.MESSAGE);
    if (m.step() >= silentFromStep) {
      return;
    }
    TaskPartition partition = partitions.get(m.session());
    if (partition != null && restartFault.due(m.step())) {
      LOG.warn("task {}: fault injection: state of session {} lost at step {}", taskId,
          partition.session(), m.step());
      partitions.end(m.session());
      partition = null;
    }
    if (partition == null) {
      if (m.step() != 0) {
        askToRejoin(m.session());
        return;
      }
      partition = join(m.session());
      if (partition == null) {
        return;
      }
    }
    if (!partition.expects(m)) {
      if (!partition.isLive()) {
        askToRejoin(m.session());
      }
      counters.inc("stale");
      return;
    }
    rejoinAsked.remove(m.session());
    collector.emit(Streams.REPORTS, new Values(partition.update(m)));
    collector.emit(Streams.READY, new Values(partition.migrate(m.step())));
  }

  /**
   * Goes back to the rewind's checkpoint — restoring the session first when this task lost it —
   * and forwards the rewind: the resampler goes back on the first task's word, before any
   * report done again.
   */
  private void rewind(RewindMessage r) {
    if (r.abortedStep() >= silentFromStep) {
      return;
    }
    TaskPartition partition = partitions.get(r.session());
    if (partition == null && checkpoints != null && checkpoints.hasSession(r.session())) {
      partition = join(r.session());
    }
    if (partition == null) {
      counters.inc("stale");
      return;
    }
    partition.rewind(r);
    if (!partition.isLive()) {
      rejoinAsked.remove(r.session()); // a rewind without this task: ask again
    }
    collector.emit(Streams.REWINDS, new Values(r));
  }

  /** Outside a session that has begun: asks once to be taken in at the next checkpoint. */
  private void askToRejoin(String session) {
    if (checkpoints == null || !checkpoints.hasSession(session)) {
      counters.inc("stale");
      return;
    }
    if (rejoinAsked.add(session)) {
      counters.inc("rejoins");
      LOG.warn("task {}: not taking part in session {}: asking to be taken in again", taskId,
          session);
      collector.emit(Streams.REJOINS, new Values(new RejoinMessage(session, participant())));
    }
  }

  private String participant() {
    return RejoinMessage.scanMatcher(taskId);
  }

  /** This task's part of the session, opened (or opened again); null when it cannot be. */
  private TaskPartition join(String session) {
    try {
      TaskPartition partition = TaskPartition.open(session, taskId, taskCount, settings.slam(),
          updater, transports, settings.stepTimeout(), counters::inc, checkpoints);
      partitions.put(session, partition);
      return partition;
    } catch (TransportException e) {
      partitions.end(session);
      LOG.error("task {}: cannot serve session {}: {}", taskId, session, e.getMessage());
      return null;
    }
  }

  @Override
  public void cleanup() {
    partitions.closeAll();
  }

  @Override
  public void declareOutputFields(OutputFieldsDeclarer d) {
    d.declareStream(Streams.REPORTS, new Fields(Streams.MESSAGE));
    d.declareStream(Streams.READY, new Fields(Streams.MESSAGE));
    d.declareStream(Streams.REWINDS, new Fields(Streams.MESSAGE));
    d.declareStream(Streams.REJOINS, new Fields(Streams.MESSAGE));
  }
}
