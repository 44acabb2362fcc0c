package org.stormslam.topology.step;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import java.time.Duration;
import java.util.ArrayList;
import java.util.HashMap;
import java.util.HashSet;
import java.util.List;
import java.util.Map;
import java.util.Optional;
import java.util.Set;
import java.util.TreeSet;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.FilterStep;
import org.stormslam.core.filter.ParticleValue;
import org.stormslam.core.wire.PoseReply.Timing;
import org.stormslam.topology.broker.TransportException;
import org.stormslam.topology.checkpoint.Checkpoints;
import org.stormslam.topology.kryo.SlamKryo;
import org.stormslam.topology.messages.AssignmentMessage;
import org.stormslam.topology.messages.BestPathMessage;
import org.stormslam.topology.messages.ParticleValuesMessage;
import org.stormslam.topology.messages.RewindMessage;
import org.stormslam.topology.messages.StepOutcome;
import org.stormslam.topology.messages.TaskStepReport;
import org.stormslam.topology.transport.ParticleTransport;

/**
 * The resampler's side of one session: gathers every live task's report of a step, decides the
 * step with the core's {@link FilterStep} (in global index order, exactly as the serial core),
 * reassigns a resampled generation ({@link Reassignment}) and sends the assignment and the
 * moving values over the transport. Every step ends with a broadcast (possibly "unchanged") so
 * that tasks never wait for one that does not come.
 *
 * <p>A task whose report does not come within the step timeout is lost for the session: its
 * particles get weight 0, the step resamples from the survivors (forced), and the N new
 * particles are assigned to the live tasks only — the map keeps growing with fewer workers.
 */
public final class ResamplerSession implements AutoCloseable {

  private static final Logger LOG = LoggerFactory.getLogger(ResamplerSession.class);

  /** How a step ended. */
  public sealed interface StepEnd permits Completed, Rewound {}

  /** A finished step: the answer for the dispatcher and the best path for the map builder. */
  public record Completed(StepOutcome outcome, BestPathMessage path) implements StepEnd {}

  /** A step given up: every participant goes back to a checkpoint. */
  public record Rewound(RewindMessage rewind) implements StepEnd {}

  private final String id;
  private final int taskCount;
  private final SlamConfig config;
  private final FilterStep filterStep;
  private final ParticleTransport transport;
  private final Duration timeout;
  private final StepEvents events;
  private final Kryo kryo = SlamKryo.create();
  private final Checkpoints checkpoints;
  private TrajectoryTree tree = new TrajectoryTree();
  private final Map<Integer, TaskStepReport> reports = new HashMap<>();
  /** The tasks taking part, ascending; a task that stopped answering is removed. */
  private final TreeSet<Integer> live = new TreeSet<>();
  private long step;
  private long firstReportAt;
  /**
   * The rewinds applied, by id: a task forwards every rewind it takes, and a late copy (from a
   * task that was slow to restore, after a newer rewind) must not send the resampler back again.
   */
  private final Set<Long> applied = new HashSet<>();

  private ResamplerSession(String id, int taskCount, SlamConfig config,
      ParticleTransport transport, Duration timeout, StepEvents events, Checkpoints checkpoints) {
    this.id = id;
    this.checkpoints = checkpoints;
    this.taskCount = taskCount;
    this.config = config;
    this.filterStep = new FilterStep(config);
    this.transport = transport;
    this.timeout = timeout;
    this.events = events;
    for (int t = 0; t < taskCount; t++) {
      live.add(t);
    }
  }

  /** @param checkpoints the session's checkpoints; null: none (lost tasks are dropped) */
  public static ResamplerSession open(String id, int taskCount, SlamConfig config,
      ParticleTransport.Opener opener, Duration timeout, StepEvents events,
      Checkpoints checkpoints) throws TransportException {
    return new ResamplerSession(id, taskCount, config, opener.open(id, taskCount, timeout),
        timeout, events, checkpoints);
  }

  public String id() {
    return id;
  }

  /** Takes a task's report; the step's result once every live task has reported. */
  public Optional<Completed> offer(TaskStepReport r) {
    if (r.step() < step || !live.contains(r.taskId())) {
      events.count("stale");
      return Optional.empty();
    }
    if (r.step() > step) {
      // the dispatcher abandoned the step we were gathering; this one replaces it
      reports.clear();
      step = r.step();
    }
    if (reports.isEmpty()) {
      firstReportAt = System.nanoTime();
    }
    if (reports.putIfAbsent(r.taskId(), r) != null) {
      events.count("stale");
      return Optional.empty();
    }
    return reports.size() == live.size() ? complete(false) : Optional.empty();
  }

  /**
   * A step whose reports are not all in within the step timeout goes on without the tasks
   * that did not report: they are lost for the session. With checkpoints, every participant
   * goes back to the last complete one, and the live tasks share the N particles and do the
   * steps since again — the run ends as if nothing had happened. Without, the lost tasks'
   * particles are dropped and the step resamples from the live tasks'.
   */
  public Optional<StepEnd> checkTimeout(long nowNanos) {
    if (reports.isEmpty() || nowNanos - firstReportAt < timeout.toNanos()) {
      return Optional.empty();
    }
    List<Integer> lost = new ArrayList<>(live);
    lost.removeAll(reports.keySet());
    lost.forEach(t -> events.count("tasks_lost"));
    live.removeAll(lost);
    if (checkpoints != null) {
      Optional<Rewound> rewound = rewind(lost);
      if (rewound.isPresent()) {
        return Optional.of(rewound.get());
      }
    }
    LOG.warn("session {}: step {}: ScanMatcher tasks {} did not report within {}: their"
        + " particles are dropped and the step resamples from the {} live tasks", id, step, lost,
        timeout, live.size());
    return complete(true).map(c -> c);
  }

  /** Back to the last complete checkpoint; empty when the store cannot say which it is. */
  private Optional<Rewound> rewind(List<Integer> lost) {
    long[] to = new long[1];
    if (!checkpoints.attempt("resampler", id, () -> to[0] = checkpoints.lastComplete(id))) {
      events.count("checkpoint_errors");
      return Optional.empty();
    }
    RewindMessage r = new RewindMessage(id, step, to[0],
        live.stream().mapToInt(Integer::intValue).toArray());
    LOG.warn("session {}: step {}: ScanMatcher tasks {} did not report within {}: back to "
        + "checkpoint {}, the {} live tasks take their particles and redo the steps since", id,
        step, lost, timeout, to[0], live.size());
    goBack(r);
    try {
      transport.broadcastAssignment(SlamKryo.encode(kryo, r));
    } catch (TransportException e) {
      // the tasks keep waiting for an assignment, time out and keep their particles: the
      // dispatcher then abandons the replayed step (no recovery without the broker)
      events.count("broker_errors");
      LOG.error("session {}: rewind not delivered: {}", id, e.getMessage());
    }
    return Optional.of(new Rewound(r));
  }

  /**
   * A rewind the dispatcher decided (a step's reassignment did not complete or passed its
   * deadline, a participant rejoins, the dispatcher resumed), as a task forwards it before its
   * next report; applied once, whichever task's copy comes first.
   */
  public void rewind(RewindMessage r) {
    if (checkpoints != null && !applied.contains(r.id())) {
      goBack(r);
    }
  }

  private void goBack(RewindMessage r) {
    applied.add(r.id());
    events.count("rewinds");
    if (r.toStep() == Checkpoints.START) {
      tree = new TrajectoryTree();
    } else if (!checkpoints.attempt("resampler", id, () -> tree = TrajectoryTree.read(new Input(
        checkpoints.store().get(id, Checkpoints.resamplerKey(r.toStep())))))) {
      // the store failed under the rewind: the tree stays as it is (the result will differ)
      events.count("checkpoint_errors");
    }
    live.clear();
    for (int t : r.liveTasks()) {
      live.add(t);
    }
    reports.clear();
    step = r.toStep() + 1;
  }

  private Optional<Completed> complete(boolean tasksLost) {
    try {
      return Optional.of(decide(tasksLost));
    } catch (IllegalArgumentException e) {
      events.count("invalid");
      LOG.error("session {}: step {} not resampled: {}", id, step, e.getMessage());
      return Optional.empty();
    } finally {
      reports.clear();
      step++;
    }
  }

  /** @param tasksLost whether tasks were lost this step: their particles are missing */
  private Completed decide(boolean tasksLost) {
    long t0 = System.nanoTime();
    int n = config.particles();
    ParticleValue[] values = new ParticleValue[n];
    long[][] patchIds = new long[n][];
    int[] taskOf = new int[n];
    StepCosts costs = new StepCosts();
    for (TaskStepReport r : reports.values()) {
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
      costs.add(r);
    }
    for (int i = 0; i < n; i++) {
      if (values[i] == null) {
        if (!tasksLost) {
          throw new IllegalArgumentException("no task reported particle " + i);
        }
        // a lost task's particle: weight 0, never drawn, never the best
        patchIds[i] = new long[0];
        taskOf[i] = live.first();
      }
    }
    tree.extend(values);
    FilterStep.Decision d = filterStep.decide(step, values, tasksLost);
    AssignmentMessage broadcast = AssignmentMessage.unchanged(id, step);
    Reassignment.Plan plan = null;
    if (d.resampled()) {
      events.count("resamplings");
      plan = Reassignment.plan(id, step, taskCount, live, d.parents(), values, patchIds, taskOf);
      broadcast = plan.broadcast();
      tree.resampled(d.parents());
    }
    send(broadcast, plan);
    if (checkpoints != null && checkpoints.isCheckpoint(step)) {
      Output out = new Output(4096, SlamKryo.MAX_MESSAGE_BYTES);
      tree.write(out);
      long at = step;
      if (!checkpoints.attempt("resampler", id,
          () -> checkpoints.store().put(id, Checkpoints.resamplerKey(at), out.toBytes()))) {
        // without this part the dispatcher does not mark the checkpoint complete
        events.count("checkpoint_errors");
      }
    }
    double resampleMs = (System.nanoTime() - t0) / 1e6;
    List<Timing> timings = costs.timings(taskCount, resampleMs, d,
        plan == null ? 0 : plan.assignmentMs(), plan == null ? 0 : plan.particlesMoved(),
        live.size());
    int[] liveTasks = live.stream().mapToInt(Integer::intValue).toArray();
    return new Completed(
        new StepOutcome(id, step, d.bestPose(), d.estimate().covariance(), timings, liveTasks),
        tree.pathChange(id, step, d.bestDescendant()));
  }

  private void send(AssignmentMessage broadcast, Reassignment.Plan plan) {
    try {
      transport.broadcastAssignment(SlamKryo.encode(kryo, broadcast));
      if (plan != null) {
        for (Map.Entry<Integer, List<ParticleValue>> e : plan.movingIn().entrySet()) {
          transport.sendToTask(e.getKey(), SlamKryo.encode(kryo,
              new ParticleValuesMessage(id, step, e.getKey(), e.getValue())));
        }
      }
    } catch (TransportException e) {
      // the tasks time out and keep their particles (ParticleMigration)
      events.count("broker_errors");
      LOG.error("session {}: step {}: reassignment not delivered: {}", id, step,
          e.getMessage());
    }
  }

  /**
   * The session is over: its checkpoints go, then its queues (in that order: whoever sees the
   * queues gone knows the checkpoints are).
   */
  public void end() {
    if (checkpoints != null && !checkpoints.attempt("resampler", id,
        () -> checkpoints.store().deleteSession(id))) {
      // Redis expires the session's keys (RedisCheckpointStore.SESSION_TTL)
      events.count("checkpoint_errors");
    }
    transport.deleteSession();
    close();
  }

  @Override
  public void close() {
    transport.close();
  }
}
