package org.stormslam.topology.bolts;

import com.esotericsoftware.kryo.Kryo;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.Collections;
import java.util.HashMap;
import java.util.List;
import java.util.Map;
import java.util.TreeSet;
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
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.ParticleValue;
import org.stormslam.core.filter.PoseEstimate;
import org.stormslam.core.filter.Resampling;
import org.stormslam.core.filter.TrajectoryNode;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.random.CounterRng;
import org.stormslam.core.wire.PoseReply.Timing;
import org.stormslam.topology.SlamTopology;
import org.stormslam.topology.Streams;
import org.stormslam.topology.TopologySettings;
import org.stormslam.topology.assign.Assignment;
import org.stormslam.topology.assign.HungarianAssignment;
import org.stormslam.topology.assign.MapFootprint;
import org.stormslam.topology.assign.ReassignmentProblem;
import org.stormslam.topology.broker.ReassignmentTransport;
import org.stormslam.topology.broker.TransportException;
import org.stormslam.topology.kryo.SlamKryo;
import org.stormslam.topology.messages.AssignmentMessage;
import org.stormslam.topology.messages.BestPathMessage;
import org.stormslam.topology.messages.ParticleValuesMessage;
import org.stormslam.topology.messages.StepOutcome;
import org.stormslam.topology.messages.TaskStepReport;

/**
 * Gathers every task's particle values of a step and does the serial part of the filter, in
 * global index order exactly as {@link org.stormslam.core.filter.SlamProcessor}: normalise,
 * Neff, best particle, low-variance resampling. After a resampling it computes where the new
 * particles live (Hungarian assignment, cost = patches the destination lacks), broadcasts the
 * assignment on the session's topic exchange and sends the values of relocated particles to
 * their new tasks' queues. Every step ends with a broadcast (possibly "unchanged") so that tasks
 * never wait for one that does not come.
 *
 * <p>It also keeps the whole trajectory tree: tasks report only the newest node of each
 * particle, and this bolt links it to the particle's parent.
 *
 * <p>A task whose report does not come within the step timeout is lost for the session: its
 * particles get weight 0, the step resamples from the survivors (forced), and the N new
 * particles are assigned to the live tasks only — the map keeps growing with fewer workers.
 */
public final class ResamplingBolt extends BaseRichBolt {

  private static final Logger LOG = LoggerFactory.getLogger(ResamplingBolt.class);

  /** Nominal wire size of a patch, the unit of the reassignment cost (bytes moved). */
  static final int NOMINAL_PATCH_BYTES = 2048;

  private transient OutputCollector collector;
  private transient TopologySettings settings;
  private transient SlamConfig config;
  private transient int taskCount;
  private transient Kryo kryo;
  private transient Counters counters;
  private transient Session session;

  @Override
  public void prepare(Map<String, Object> conf, TopologyContext context, OutputCollector out) {
    this.collector = out;
    this.settings = TopologySettings.fromStormConf(conf);
    this.config = settings.slam();
    this.taskCount = context.getComponentTasks(SlamTopology.SCAN_MATCHER).size();
    this.kryo = SlamKryo.create();
    this.counters = new Counters(context, "resampler", "stale", "invalid", "resamplings",
        "broker_errors", "tasks_lost");
  }

  private static final class Session implements AutoCloseable {
    final String id;
    final ReassignmentTransport transport;
    long step;
    final Map<Integer, TaskStepReport> reports = new HashMap<>();
    /** The tasks taking part, ascending; a task that stopped answering is removed. */
    final TreeSet<Integer> live = new TreeSet<>();
    long firstReportAt;
    /** The full trajectory node of every current particle (null before step 0). */
    TrajectoryNode[] nodes;
    /** The best path last sent to the map builder, root first. */
    List<TrajectoryNode> sentPath = new ArrayList<>();

    Session(String id, ReassignmentTransport transport, int taskCount) {
      this.id = id;
      this.transport = transport;
      for (int t = 0; t < taskCount; t++) {
        live.add(t);
      }
    }

    @Override
    public void close() {
      transport.close();
    }
  }

  @Override
  public void execute(Tuple t) {
    if (TupleUtils.isTick(t)) {
      checkTimeout();
      return;
    }
    TaskStepReport r = (TaskStepReport) t.getValueByField(Streams.MESSAGE);
    if (session == null || !session.id.equals(r.session())) {
      if (r.step() != 0 || !startSession(r.session())) {
        counters.inc("stale");
        return;
      }
    }
    if (r.step() < session.step || !session.live.contains(r.taskId())) {
      counters.inc("stale");
      return;
    }
    if (r.step() > session.step) {
      // the dispatcher abandoned the step we were gathering; this one replaces it
      session.reports.clear();
      session.step = r.step();
    }
    if (session.reports.isEmpty()) {
      session.firstReportAt = System.nanoTime();
    }
    if (session.reports.putIfAbsent(r.taskId(), r) != null) {
      counters.inc("stale");
      return;
    }
    if (session.reports.size() == session.live.size()) {
      completeStep(false);
    }
  }

  private void completeStep(boolean tasksLost) {
    try {
      resample(tasksLost);
    } catch (IllegalArgumentException e) {
      counters.inc("invalid");
      LOG.error("session {}: step {} not resampled: {}", session.id, session.step,
          e.getMessage());
    }
    session.reports.clear();
    session.step++;
  }

  private boolean startSession(String id) {
    if (session != null) {
      // the tasks have left it already: they report for the new session only after that
      session.transport.deleteSession();
      session.close();
      session = null;
    }
    try {
      session = new Session(id, ReassignmentTransport.open(
          settings.amqpUrl(), id, taskCount, settings.stepTimeout()), taskCount);
      return true;
    } catch (TransportException e) {
      counters.inc("broker_errors");
      LOG.error("cannot serve session {}: {}", id, e.getMessage());
      return false;
    }
  }

  /** @param tasksLost whether tasks were lost this step: their particles are missing */
  private void resample(boolean tasksLost) {
    long t0 = System.nanoTime();
    int n = config.particles();
    long step = session.step;
    ParticleValue[] values = new ParticleValue[n];
    long[][] patchIds = new long[n][];
    int[] taskOf = new int[n];
    long evaluations = 0;
    double scanMatchMs = 0;
    double mapUpdateMs = 0;
    double computeSum = 0;
    double computeMax = 0;
    double gcMax = 0;
    for (TaskStepReport r : session.reports.values()) {
      List<long[]> ids = r.patchIds();
      for (int k = 0; k < r.values().size(); k++) {
        ParticleValue v = r.values().get(k);
        if (v.index() >= n || values[v.index()] != null || v.node() == null) {
          throw new IllegalArgumentException("task " + r.taskId() + " reports particle "
              + v.index() + " twice, out of range or without its node");
        }
        values[v.index()] = v;
        patchIds[v.index()] = ids.get(k);
        taskOf[v.index()] = r.taskId();
      }
      evaluations += r.scoreEvaluations();
      scanMatchMs += r.scanMatchMs();
      mapUpdateMs += r.mapUpdateMs();
      computeSum += r.computeMs();
      computeMax = Math.max(computeMax, r.computeMs());
      gcMax = Math.max(gcMax, r.gcMs());
    }
    double[] logWeights = new double[n];
    double[] weightSums = new double[n];
    List<Pose2D> poses = new ArrayList<>(n);
    TrajectoryNode[] nodes = new TrajectoryNode[n];
    int anyLive = session.live.first();
    for (int i = 0; i < n; i++) {
      if (values[i] == null) {
        if (!tasksLost) {
          throw new IllegalArgumentException("no task reported particle " + i);
        }
        // a lost task's particle: weight 0, never drawn, never the best
        logWeights[i] = Double.NEGATIVE_INFINITY;
        weightSums[i] = Double.NEGATIVE_INFINITY;
        poses.add(Pose2D.ZERO);
        patchIds[i] = new long[0];
        taskOf[i] = anyLive;
        continue;
      }
      ParticleValue v = values[i];
      logWeights[i] = v.logWeight();
      weightSums[i] = v.weightSum();
      poses.add(v.pose());
      TrajectoryNode head = v.node();
      nodes[i] = new TrajectoryNode(session.nodes == null ? null : session.nodes[i],
          head.readingIndex(), head.stamp(), head.pose());
    }
    double[] weights = Resampling.normalize(logWeights, config.ogain());
    double neff = Resampling.neff(weights);
    PoseEstimate estimate = PoseEstimate.of(poses, weights);
    Pose2D bestPose = poses.get(Resampling.best(weightSums));
    boolean resample = tasksLost || (step > 0 && neff < config.resampleThreshold() * n);
    double assignmentMs = 0;
    int moved = 0;
    AssignmentMessage broadcast;
    Map<Integer, List<ParticleValue>> movingIn = new HashMap<>();
    if (resample) {
      counters.inc("resamplings");
      int[] parents =
          Resampling.lowVariance(weights, CounterRng.forStep(config.seed(), step).nextDouble());
      long[][] heldSorted = heldByTask(taskOf, patchIds);
      long a0 = System.nanoTime();
      Assignment a = assign(parents, taskOf, patchIds, heldSorted);
      assignmentMs = (System.nanoTime() - a0) / 1e6;
      moved = a.particlesMoved();
      int[] newTask = a.taskOfParticle();
      List<long[]> missing = new ArrayList<>(n);
      TrajectoryNode[] next = new TrajectoryNode[n];
      double[] nextSums = new double[n];
      for (int j = 0; j < n; j++) {
        int k = parents[j];
        next[j] = nodes[k];
        nextSums[j] = weightSums[k];
        if (newTask[j] == taskOf[k]) {
          missing.add(new long[0]);
        } else {
          missing.add(notIn(patchIds[k], heldSorted[newTask[j]]));
          ParticleValue pv = values[k];
          movingIn.computeIfAbsent(newTask[j], x -> new ArrayList<>())
              .add(new ParticleValue(j, pv.pose(), 0, pv.weightSum(), pv.node()));
        }
      }
      broadcast = new AssignmentMessage(session.id, step, newTask, parents, missing);
      nodes = next;
      weightSums = nextSums;
    } else {
      broadcast = AssignmentMessage.unchanged(session.id, step);
    }
    session.nodes = nodes;
    try {
      session.transport.broadcastAssignment(SlamKryo.encode(kryo, broadcast));
      for (Map.Entry<Integer, List<ParticleValue>> e : movingIn.entrySet()) {
        session.transport.sendToTask(e.getKey(), SlamKryo.encode(kryo,
            new ParticleValuesMessage(session.id, step, e.getKey(), e.getValue())));
      }
    } catch (TransportException e) {
      // the tasks time out and keep their particles (ScanMatcherBolt#exchange)
      counters.inc("broker_errors");
      LOG.error("session {}: step {}: reassignment not delivered: {}", session.id, step,
          e.getMessage());
    }
    double resampleMs = (System.nanoTime() - t0) / 1e6;
    double computeMean = computeSum / taskCount;
    List<Timing> timings = List.of(
        new Timing("score_evaluations", evaluations),
        new Timing("scan_match_ms", scanMatchMs),
        new Timing("map_update_ms", mapUpdateMs),
        new Timing("resample_ms", resampleMs),
        new Timing("resampled", resample ? 1 : 0),
        new Timing("neff", neff),
        new Timing("compute_mean_ms", computeMean),
        new Timing("compute_max_ms", computeMax),
        new Timing("imbalance_ms", computeMax - computeMean),
        new Timing("assignment_ms", assignmentMs),
        new Timing("particles_moved", moved),
        new Timing("live_tasks", session.live.size()),
        new Timing("gc_ms", gcMax));
    int[] live = session.live.stream().mapToInt(Integer::intValue).toArray();
    collector.emit(Streams.OUTCOMES, new Values(
        new StepOutcome(session.id, step, bestPose, estimate.covariance(), timings, live)));
    collector.emit(Streams.PATHS, new Values(pathChange(nodes[Resampling.best(weightSums)])));
  }

  /** The Hungarian assignment over the live tasks (numbered 0 … L−1 for the solver). */
  private Assignment assign(int[] parents, int[] taskOf, long[][] patchIds, long[][] held) {
    int n = parents.length;
    int[] liveIds = session.live.stream().mapToInt(Integer::intValue).toArray();
    int[] slotOf = new int[taskCount];
    long[][] liveHeld = new long[liveIds.length][];
    for (int k = 0; k < liveIds.length; k++) {
      slotOf[liveIds[k]] = k;
      liveHeld[k] = held[liveIds[k]];
    }
    MapFootprint[] maps = new MapFootprint[n];
    int[] parentSlot = new int[n];
    for (int k = 0; k < n; k++) {
      int[] sizes = new int[patchIds[k].length];
      Arrays.fill(sizes, NOMINAL_PATCH_BYTES);
      maps[k] = new MapFootprint(patchIds[k], sizes);
      parentSlot[k] = slotOf[taskOf[k]];
    }
    Assignment a = HungarianAssignment.assign(new ReassignmentProblem(liveIds.length, parents,
        parentSlot, maps, liveHeld));
    int[] tasks = a.taskOfParticle();
    for (int j = 0; j < n; j++) {
      tasks[j] = liveIds[tasks[j]];
    }
    return new Assignment(tasks, a.bytesMoved(), a.particlesMoved());
  }

  /** The distinct patch ids each task holds, sorted. */
  private long[][] heldByTask(int[] taskOf, long[][] patchIds) {
    long[][] held = new long[taskCount][];
    for (int t = 0; t < taskCount; t++) {
      int total = 0;
      for (int k = 0; k < taskOf.length; k++) {
        if (taskOf[k] == t) {
          total += patchIds[k].length;
        }
      }
      long[] all = new long[total];
      int at = 0;
      for (int k = 0; k < taskOf.length; k++) {
        if (taskOf[k] == t) {
          System.arraycopy(patchIds[k], 0, all, at, patchIds[k].length);
          at += patchIds[k].length;
        }
      }
      held[t] = Arrays.stream(all).sorted().distinct().toArray();
    }
    return held;
  }

  private static long[] notIn(long[] ids, long[] sorted) {
    return Arrays.stream(ids).filter(id -> Arrays.binarySearch(sorted, id) < 0).toArray();
  }

  /** The best path as a change of the one sent last: the common prefix is kept. */
  private BestPathMessage pathChange(TrajectoryNode leaf) {
    List<TrajectoryNode> path = new ArrayList<>();
    for (TrajectoryNode node = leaf; node != null; node = node.parent()) {
      path.add(node);
    }
    Collections.reverse(path);
    int keep = 0;
    List<TrajectoryNode> sent = session.sentPath;
    while (keep < sent.size() && keep < path.size() && sent.get(keep) == path.get(keep)) {
      keep++;
    }
    int m = path.size() - keep;
    int[] indices = new int[m];
    double[] stamps = new double[m];
    Pose2D[] poses = new Pose2D[m];
    for (int k = 0; k < m; k++) {
      TrajectoryNode node = path.get(keep + k);
      indices[k] = node.readingIndex();
      stamps[k] = node.stamp();
      poses[k] = node.pose();
    }
    session.sentPath = path;
    return new BestPathMessage(session.id, session.step, keep, indices, stamps, poses);
  }

  /**
   * A step whose reports are not all in within the step timeout goes on without the tasks
   * that did not report: they are lost for the session.
   */
  private void checkTimeout() {
    if (session == null || session.reports.isEmpty()
        || System.nanoTime() - session.firstReportAt < settings.stepTimeout().toNanos()) {
      return;
    }
    List<Integer> lost = new ArrayList<>(session.live);
    lost.removeAll(session.reports.keySet());
    for (int t : lost) {
      counters.inc("tasks_lost");
    }
    session.live.removeAll(lost);
    LOG.warn("session {}: step {}: ScanMatcher tasks {} did not report within {}: their"
        + " particles are dropped and the step resamples from the {} live tasks", session.id,
        session.step, lost, settings.stepTimeout(), session.live.size());
    completeStep(true);
  }

  @Override
  public void cleanup() {
    if (session != null) {
      session.close();
    }
  }

  @Override
  public Map<String, Object> getComponentConfiguration() {
    return Map.of(Config.TOPOLOGY_TICK_TUPLE_FREQ_SECS, 1);
  }

  @Override
  public void declareOutputFields(OutputFieldsDeclarer d) {
    d.declareStream(Streams.OUTCOMES, new Fields(Streams.MESSAGE));
    d.declareStream(Streams.PATHS, new Fields(Streams.MESSAGE));
  }
}
