package org.stormslam.topology.bolts;

import java.util.ArrayList;
import java.util.Arrays;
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
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.MapRelocalizer;
import org.stormslam.core.filter.OdometryPairing;
import org.stormslam.core.filter.Trajectories;
import org.stormslam.core.filter.TrajectoryNode;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.map.MapBuilder;
import org.stormslam.core.map.OccupancyMap;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.wire.MapReply;
import org.stormslam.core.wire.TrajectoryReply;
import org.stormslam.topology.checkpoint.Checkpoints.TakenScan;
import org.stormslam.topology.checkpoint.Checkpoints;
import org.stormslam.topology.ids.Streams;
import org.stormslam.topology.messages.BestPathMessage;
import org.stormslam.topology.messages.ReadingMessage;
import org.stormslam.topology.messages.RejoinMessage;
import org.stormslam.topology.settings.TopologySettings;

/**
 * The renderable map and the corrected trajectory, as the serial core makes them at the end
 * of a run: the processed readings ray-traced along the best particle's path
 * ({@link MapBuilder}), and a pose for every reading ({@link Trajectories#assemble}).
 *
 * <p>Built every {@code map_update_interval} seconds of log time, as GMapping publishes maps,
 * and once more when the session goes quiet (no new step for a tick, 1 s): that build is
 * settled — its trajectory has the readings between processed ones matched on the map too
 * (matchBetweenSigma; the bolt keeps their scans for it), which costs a match for each and so is
 * not done while steps keep coming — and so the last map and settled trajectory of a replay are
 * those of its last step, equal to the serial core's. Each build
 * ray-traces only the readings since the last snapshot the best path still shares (counter
 * {@code mapbuilder.registered}).
 *
 * <p>A map builder that lost a session that has begun (its worker was restarted) takes the
 * readings from the session's log in the checkpoint store and asks the dispatcher to be taken in
 * again: the rewind that follows makes the resampler send the whole best path.
 */
public final class MapBuildingBolt extends BaseRichBolt {

  private static final Logger LOG = LoggerFactory.getLogger(MapBuildingBolt.class);

  private transient OutputCollector collector;
  private transient SlamConfig config;
  private transient Counters counters;
  private transient SessionStates<Session> sessions;
  private transient Checkpoints checkpoints;
  private transient RestartFault restartFault;

  @Override
  public void prepare(Map<String, Object> conf, TopologyContext context, OutputCollector out) {
    this.collector = out;
    this.config = TopologySettings.fromStormConf(conf).slam();
    this.counters = new Counters(context, "mapbuilder", "stale", "maps", "incomplete",
        "registered", "restored", "repeated");
    this.checkpoints = Checkpoints.fromStormConf(conf);
    this.restartFault = RestartFault.of(conf, RejoinMessage.MAP_BUILDER);
    this.sessions = new SessionStates<>(conf, "map builder", session -> { });
  }

  private static final class Session {
    final String id;
    /** Keeps the map of the last build; the next one registers only what changed. */
    final MapBuilder builder;
    final List<StampedPose> odometry = new ArrayList<>();
    final List<Long> sequences = new ArrayList<>();
    final Map<Integer, LaserReading> processed = new HashMap<>();
    /** The readings not processed, with matchBetweenSigma: matched on the map when settling. */
    final Map<Integer, LaserReading> between = new HashMap<>();
    final List<TrajectoryNode> path = new ArrayList<>();
    long pathStep = -1;
    long settledStep = -1;
    double lastMapStamp = Double.NEGATIVE_INFINITY;
    boolean changedSinceTick;
    boolean warnedRepeated;

    Session(String id, SlamConfig config) {
      this.id = id;
      this.builder = new MapBuilder(config);
    }
  }

  @Override
  public void execute(Tuple t) {
    if (TupleUtils.isTick(t)) {
      for (Session session : sessions.all()) {
        if (session.pathStep > session.settledStep && !session.changedSinceTick) {
          build(session, true);
        }
        session.changedSinceTick = false;
      }
      return;
    }
    switch (t.getSourceStreamId()) {
      case Streams.ENDS -> sessions.end(t.getString(0));
      case Streams.ODOMETRY -> odometry(t.getStringByField("session"),
          t.getIntegerByField("readingIndex"), t.getLongByField("sequence"),
          t.getDoubleByField("stamp"), (Pose2D) t.getValueByField("odometry"),
          (LaserReading) t.getValueByField("between"));
      case Streams.READINGS -> {
        ReadingMessage m = (ReadingMessage) t.getValueByField(Streams.MESSAGE);
        Session session = current(m.session(), m.readingIndex() == 0);
        if (session != null) {
          session.processed.put(m.readingIndex(), m.reading());
        }
      }
      case Streams.PATHS -> {
        BestPathMessage m = (BestPathMessage) t.getValueByField(Streams.MESSAGE);
        if (sessions.get(m.session()) != null && restartFault.due(m.step())) {
          LOG.warn("fault injection: state of session {} lost at step {}", m.session(), m.step());
          sessions.lose(m.session());
        }
        path(m);
      }
      default -> counters.inc("stale");
    }
  }

  /**
   * The state of session {@code id}, or null: a new one starts at 0, one that has begun
   * without this bolt is restored from the checkpoint store.
   */
  private Session current(String id, boolean first) {
    Session session = sessions.get(id);
    if (session != null) {
      return session;
    }
    if (first) {
      session = new Session(id, config);
      sessions.put(id, session);
      return session;
    }
    if (checkpoints != null && checkpoints.hasSession(id)
        && checkpoints.attempt("map builder", id, () -> restore(id))) {
      return sessions.get(id);
    }
    counters.inc("stale");
    return null;
  }

  private void restore(String id) {
    Session restored = new Session(id, config);
    // the log keeps scans as sent: paired again from the first, as the dispatcher paired them
    OdometryPairing pairing = new OdometryPairing(config);
    for (TakenScan s : checkpoints.scansFrom(id, 0)) {
      LaserReading reading = pairing.pair(s.reading());
      restored.odometry.add(new StampedPose(reading.stamp(), reading.odometry()));
      restored.sequences.add(s.sequence());
      if (s.processed()) {
        restored.processed.put(s.index(), reading);
      } else if (config.matchBetweenSigma() > 0) {
        restored.between.put(s.index(), reading);
      }
    }
    sessions.put(id, restored);
    counters.inc("restored");
    LOG.warn("session {}: taken up again from its log of {} scans; asking for the whole path",
        id, restored.odometry.size());
    collector.emit(Streams.REJOINS, new Values(new RejoinMessage(id, RejoinMessage.MAP_BUILDER)));
  }

  private void odometry(
      String id, int index, long sequence, double stamp, Pose2D odometry, LaserReading between) {
    Session session = current(id, index == 0);
    if (session == null) {
      return;
    }
    if (index != session.odometry.size()) {
      counters.inc("stale");
      return;
    }
    session.odometry.add(new StampedPose(stamp, odometry));
    session.sequences.add(sequence);
    if (between != null) {
      session.between.put(index, between);
    }
  }

  private void path(BestPathMessage m) {
    Session session = current(m.session(), m.step() == 0);
    if (session == null || m.step() <= session.pathStep || m.keep() > session.path.size()) {
      counters.inc("stale");
      return;
    }
    List<TrajectoryNode> path = session.path;
    path.subList(m.keep(), path.size()).clear();
    int[] indices = m.readingIndices();
    double[] stamps = m.stamps();
    Pose2D[] poses = m.poses();
    for (int k = 0; k < indices.length; k++) {
      TrajectoryNode parent = path.isEmpty() ? null : path.get(path.size() - 1);
      path.add(new TrajectoryNode(parent, indices[k], stamps[k], poses[k]));
    }
    session.pathStep = m.step();
    session.changedSinceTick = true;
    double stamp = path.get(path.size() - 1).stamp();
    if (stamp - session.lastMapStamp >= config.get(Parameter.map_update_interval)) {
      build(session, false);
    }
  }

  /**
   * The map and trajectory of the session's best path. Settled (the session went quiet): the
   * trajectory with the refinements the serial core makes at the end of a run, which cost a
   * match per reading between processed ones; else dead-reckoned between them.
   */
  private void build(Session session, boolean settled) {
    List<Pose2D> poses = new ArrayList<>(session.path.size());
    List<LaserReading> readings = new ArrayList<>(session.path.size());
    for (TrajectoryNode node : session.path) {
      LaserReading r = session.processed.get(node.readingIndex());
      if (r == null || node.readingIndex() >= session.odometry.size()) {
        // its reading is still on the way: the next tick builds it
        counters.inc("incomplete");
        return;
      }
      poses.add(node.pose());
      readings.add(r);
    }
    long registeredBefore = session.builder.readingsRegistered();
    OccupancyMap map = session.builder.update(poses, readings);
    counters.add("registered", session.builder.readingsRegistered() - registeredBefore);
    Trajectories.Relocalizer relocalizer = settled && config.matchBetweenSigma() > 0
        ? new MapRelocalizer(session.builder.grid(), config, session.between::get) : null;
    List<StampedPose> trajectory =
        Trajectories.assemble(session.odometry, session.path.get(session.path.size() - 1),
            config.calibrateOdometryScale(), config.blendDeadReckoning(), relocalizer,
            config.matchBetweenSigma());
    long[] sequences = new long[trajectory.size()];
    Pose2D[] corrected = new Pose2D[trajectory.size()];
    int n = 0;
    for (int k = 0; k < trajectory.size(); k++) {
      long sequence = session.sequences.get(k);
      if (n > 0 && sequence <= sequences[n - 1]) {
        // a scan the dispatcher took twice (it must not, but a log that has one must not stop
        // the map): the gateway gets the pose of its first taking
        repeated(session, sequence);
        continue;
      }
      sequences[n] = sequence;
      corrected[n++] = trajectory.get(k).pose();
    }
    long step = session.pathStep;
    collector.emit(Streams.MAPS, new Values(new MapReply(session.id, step, map),
        new TrajectoryReply(session.id, step, Arrays.copyOf(sequences, n),
            Arrays.copyOf(corrected, n), settled)));
    counters.inc("maps");
    if (settled) {
      session.settledStep = step;
    }
    session.lastMapStamp = session.path.get(session.path.size() - 1).stamp();
    LOG.debug("session {}: map of step {} ({}×{})", session.id, step, map.width(), map.height());
  }

  /** Says once per session that its log holds a scan twice (and counts the session). */
  private void repeated(Session session, long sequence) {
    if (!session.warnedRepeated) {
      session.warnedRepeated = true;
      counters.inc("repeated");
      LOG.warn("session {}: scan {} is in the session's log more than once; the trajectory keeps"
          + " its first pose (counted once as mapbuilder.repeated, not logged again)",
          session.id, sequence);
    }
  }

  @Override
  public Map<String, Object> getComponentConfiguration() {
    return Map.of(Config.TOPOLOGY_TICK_TUPLE_FREQ_SECS, 1);
  }

  @Override
  public void declareOutputFields(OutputFieldsDeclarer d) {
    d.declareStream(Streams.MAPS, new Fields("map", "trajectory"));
    d.declareStream(Streams.REJOINS, new Fields(Streams.MESSAGE));
  }
}
