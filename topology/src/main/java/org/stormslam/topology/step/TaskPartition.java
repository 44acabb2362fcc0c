package org.stormslam.topology.step;

import com.esotericsoftware.kryo.Kryo;
import java.time.Duration;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.HashMap;
import java.util.HashSet;
import java.util.LinkedHashMap;
import java.util.LinkedHashSet;
import java.util.List;
import java.util.Map;
import java.util.Set;
import java.util.concurrent.BlockingQueue;
import java.util.concurrent.LinkedBlockingQueue;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.Particle;
import org.stormslam.core.filter.ParticleUpdater;
import org.stormslam.core.filter.ParticleValue;
import org.stormslam.core.filter.TrajectoryNode;
import org.stormslam.core.map.PatchedGrid.PlacedPatch;
import org.stormslam.core.map.PatchedGrid;
import org.stormslam.topology.broker.TransportException;
import org.stormslam.topology.checkpoint.CheckpointStore;
import org.stormslam.topology.checkpoint.Checkpoints;
import org.stormslam.topology.kryo.SlamKryo;
import org.stormslam.topology.messages.MapTransferMessage;
import org.stormslam.topology.messages.ParticleValuesMessage;
import org.stormslam.topology.messages.ReadingMessage;
import org.stormslam.topology.messages.ReadyMessage;
import org.stormslam.topology.messages.RewindMessage;
import org.stormslam.topology.messages.TaskCheckpoint;
import org.stormslam.topology.messages.TaskStepReport;
import org.stormslam.topology.transport.ParticleTransport;

/**
 * One ScanMatcher task's share of one session: the particles it owns (with their maps) and its
 * end of the particle transport. Per reading, {@link #update} runs the core's
 * {@link ParticleUpdater} on them and reports their values; {@link #migrate} then takes part
 * in the step's reassignment ({@link ParticleMigration}). Owned by one thread; the transport's
 * threads only fill the two queues.
 */
public final class TaskPartition implements AutoCloseable {

  private static final Logger LOG = LoggerFactory.getLogger(TaskPartition.class);

  final String session;
  final int taskId;
  final SlamConfig config;
  final ParticleTransport transport;
  final Duration timeout;
  final StepEvents events;
  final Kryo kryo = SlamKryo.create();
  final BlockingQueue<byte[]> assignments = new LinkedBlockingQueue<>();
  final BlockingQueue<byte[]> inbox = new LinkedBlockingQueue<>();
  private final List<ParticleTransport.Subscription> subscriptions = new ArrayList<>();
  private final ParticleUpdater updater;
  private final int taskCount;
  private final Checkpoints checkpoints;
  /** Patch ids this task knows to be in the checkpoint store. */
  private final Set<Long> checkpointed = new HashSet<>();
  /** The tasks taking part, ascending (all at first; fewer after a rewind without one). */
  private int[] live;
  /**
   * The rewinds this task applied, by id: a copy that comes late (after a newer rewind) must not
   * send it back again.
   */
  private final Set<Long> applied = new HashSet<>();
  int[] indices = new int[0];
  Particle[] particles = new Particle[0];
  private long nextStep;

  private TaskPartition(String session, int taskId, int taskCount, SlamConfig config,
      ParticleUpdater updater, ParticleTransport transport, Duration timeout, StepEvents events,
      Checkpoints checkpoints) {
    this.session = session;
    this.checkpoints = checkpoints;
    this.live = RewindMessage.allTasks(taskCount);
    this.taskId = taskId;
    this.taskCount = taskCount;
    this.config = config;
    this.updater = updater;
    this.transport = transport;
    this.timeout = timeout;
    this.events = events;
  }

  /**
   * Joins session {@code session} as task {@code taskId} of {@code taskCount}.
   *
   * @param checkpoints where to write this task's part of each checkpoint; null: none
   */
  public static TaskPartition open(String session, int taskId, int taskCount, SlamConfig config,
      ParticleUpdater updater, ParticleTransport.Opener opener, Duration timeout,
      StepEvents events, Checkpoints checkpoints) throws TransportException {
    ParticleTransport transport = opener.open(session, taskCount, timeout);
    TaskPartition p = new TaskPartition(session, taskId, taskCount, config, updater, transport,
        timeout, events, checkpoints);
    try {
      p.subscriptions.add(transport.subscribeAssignments(p.assignments));
      p.subscriptions.add(transport.subscribeTask(taskId, p.inbox));
    } catch (TransportException | RuntimeException e) {
      p.close();
      throw e;
    }
    return p;
  }

  public String session() {
    return session;
  }

  /**
   * Whether {@code m} is the next reading of this session for this task (older ones are stale,
   * and a task the resampler gave up on takes no part any more).
   */
  public boolean expects(ReadingMessage m) {
    return m.session().equals(session) && m.step() >= nextStep && isLive();
  }

  /** Whether this task takes part in the session (the resampler has not given up on it). */
  public boolean isLive() {
    return position(live, taskId) >= 0;
  }


  /** Runs the step's particle updates; the values go to the resampler. */
  public TaskStepReport update(ReadingMessage m) {
    long gc0 = gcMillis();
    long t0 = System.nanoTime();
    if (m.step() == 0) {
      indices = initialPartition(config.particles(), live.length, position(live, taskId));
      particles = new Particle[indices.length];
      for (int k = 0; k < particles.length; k++) {
        particles[k] = ParticleUpdater.initialParticle(config, m.reading().odometry());
      }
    }
    nextStep = m.step() + 1;
    ParticleUpdater.Work work = updater.update(m.step(), m.readingIndex(), m.reading(),
        m.previousOdometry(), m.motionNoise(), indices, particles);
    double computeMs = (System.nanoTime() - t0) / 1e6;
    List<ParticleValue> values = new ArrayList<>(particles.length);
    List<long[]> patchIds = new ArrayList<>(particles.length);
    for (int k = 0; k < particles.length; k++) {
      values.add(particles[k].value(indices[k]));
      patchIds.add(particles[k].grid().patchIds());
    }
    return new TaskStepReport(session, m.step(), taskId, values, patchIds,
        work.scoreEvaluations(), work.scanMatchNanos() / 1e6, work.mapUpdateNanos() / 1e6,
        computeMs, gcMillis() - gc0);
  }

  /**
   * The step's reassignment — or, when the resampler gave the step up, the rewind to its last
   * checkpoint; then, at a checkpoint step, this task's part of the checkpoint. The answer is
   * this task's ready.
   */
  public ReadyMessage migrate(long step) {
    long t0 = System.nanoTime();
    ParticleMigration.Result r = new ParticleMigration(this).run(step);
    headOnly();
    if (r.rewind() != null) {
      restore(r.rewind());
    } else if (checkpoints != null && checkpoints.isCheckpoint(step)
        && !checkpoints.attempt("task " + taskId, session, () -> checkpoint(step))) {
      // without this part the dispatcher does not mark the checkpoint complete
      events.count("checkpoint_errors");
    }
    return new ReadyMessage(session, step, taskId, (System.nanoTime() - t0) / 1e6, r.bytesSent(),
        r.completed());
  }

  /**
   * Writes this task's partition after step {@code step}: the particles' values and the ids of
   * their maps' patches, and every patch not yet in the store. Exporting freezes the patches, so
   * what the store holds under an id never changes (a later write copies the patch first). The
   * part is written last: it is there only when its patches are.
   */
  private void checkpoint(long step) {
    CheckpointStore store = checkpoints.store();
    List<ParticleValue> values = new ArrayList<>(particles.length);
    List<MapTransferMessage> maps = new ArrayList<>(particles.length);
    Set<Long> held = new HashSet<>();
    Map<Long, PlacedPatch> fresh = new LinkedHashMap<>();
    for (int k = 0; k < particles.length; k++) {
      List<PlacedPatch> patches = particles[k].grid().export();
      long[] ids = new long[patches.size()];
      for (int i = 0; i < ids.length; i++) {
        PlacedPatch pp = patches.get(i);
        ids[i] = pp.patch().id();
        held.add(ids[i]);
        if (!checkpointed.contains(ids[i])) {
          fresh.putIfAbsent(ids[i], pp);
        }
      }
      values.add(particles[k].value(indices[k]));
      maps.add(new MapTransferMessage(session, step, taskId, indices[k], List.of(), ids));
    }
    Map<String, byte[]> encoded = new LinkedHashMap<>();
    fresh.forEach((id, pp) -> encoded.put(Checkpoints.patchKey(id), SlamKryo.encode(kryo, pp)));
    store.putAll(session, encoded);
    checkpointed.addAll(fresh.keySet());
    store.put(session, Checkpoints.taskKey(step, taskId), SlamKryo.encode(kryo,
        new TaskCheckpoint(new ParticleValuesMessage(session, step, taskId, values), maps)));
    // a patch no particle holds any more never comes back: the store drops it too
    checkpointed.retainAll(held);
  }

  /**
   * The dispatcher's word to go back (before the readings done again): applied unless this
   * task applied the same rewind already (the resampler's broadcast came first).
   */
  public void rewind(RewindMessage r) {
    if (!applied.contains(r.id())) {
      restore(r);
    }
  }

  /**
   * Goes back to the state after step {@code r.toStep()}: this task's share of the live tasks'
   * partition of the N particles, read from every task's part of that checkpoint (the lost
   * tasks' particles too), their maps from the store.
   */
  private void restore(RewindMessage r) {
    applied.add(r.id());
    live = r.liveTasks();
    nextStep = r.toStep() + 1;
    if (r.toStep() == Checkpoints.START || position(live, taskId) < 0) {
      // the session starts over (step 0 makes the particles again), or goes on without this
      // task (the resampler gave up on it)
      indices = new int[0];
      particles = new Particle[0];
      return;
    }
    if (!checkpoints.attempt("task " + taskId, session, () -> load(r))) {
      // the store failed under the rewind: this task keeps what it holds (the run's result
      // will differ from serial), rather than crash its worker
      events.count("checkpoint_errors");
    }
  }

  /** This task's share of the particles of checkpoint {@code r.toStep()}, from the store. */
  private void load(RewindMessage r) {
    CheckpointStore store = checkpoints.store();
    Map<Integer, ParticleValue> values = new HashMap<>();
    Map<Integer, MapTransferMessage> maps = new HashMap<>();
    for (int t = 0; t < taskCount; t++) {
      byte[] bytes = store.get(session, Checkpoints.taskKey(r.toStep(), t));
      if (bytes == null) {
        continue;
      }
      TaskCheckpoint part = SlamKryo.decode(kryo, bytes, TaskCheckpoint.class);
      part.values().values().forEach(v -> values.put(v.index(), v));
      part.maps().forEach(m -> maps.put(m.particleIndex(), m));
    }
    int[] share = initialPartition(config.particles(), live.length, position(live, taskId));
    Particle[] restored = new Particle[share.length];
    // every patch of this task's share, fetched at once
    List<Long> ids = new ArrayList<>(new LinkedHashSet<>(Arrays.stream(share)
        .mapToObj(maps::get).flatMapToLong(m -> Arrays.stream(m.allPatchIds())).boxed().toList()));
    List<byte[]> encoded = store.getAll(session, ids.stream().map(Checkpoints::patchKey).toList());
    Map<Long, PlacedPatch> patches = new HashMap<>();
    for (int k = 0; k < ids.size(); k++) {
      patches.put(ids.get(k), SlamKryo.decode(kryo, encoded.get(k), PlacedPatch.class));
    }
    for (int k = 0; k < share.length; k++) {
      restored[k] = rebuild(values.get(share[k]), maps.get(share[k]), patches);
    }
    // patch ids this task (or its earlier self, before a restart) handed out before the
    // checkpoint are never handed out again
    for (MapTransferMessage m : maps.values()) {
      for (long id : m.allPatchIds()) {
        updater.patchIds().skipPast(id);
      }
    }
    // what the store holds is exactly what this task restored; decoded patches are frozen: the
    // particles sharing one copy it before writing
    checkpointed.clear();
    checkpointed.addAll(patches.keySet());
    indices = share;
    particles = restored;
    events.count("restored");
  }

  /**
   * A particle from its value and the ids of its map's patches, each one either sent with
   * {@code m} or held here; null when a patch is neither.
   */
  Particle rebuild(ParticleValue v, MapTransferMessage m, Map<Long, PlacedPatch> held) {
    Map<Long, PlacedPatch> sent = new HashMap<>();
    for (PlacedPatch pp : m.patchesNotAlreadyThere()) {
      sent.put(pp.patch().id(), pp);
    }
    List<PlacedPatch> patches = new ArrayList<>();
    for (long id : m.allPatchIds()) {
      PlacedPatch pp = sent.containsKey(id) ? sent.get(id) : held.get(id);
      if (pp == null) {
        LOG.warn("task {}: patch {} of particle {} was neither sent nor held here",
            taskId, id, v.index());
        return null;
      }
      patches.add(pp);
    }
    PatchedGrid grid = PatchedGrid.fromPatches(config.delta(), config.xmin(), config.ymin(),
        config.xmax(), config.ymax(), patches);
    return new Particle(v.pose(), v.logWeight(), v.weightSum(), grid, v.node());
  }

  /** Where {@code taskId} stands among {@code tasks}, or −1. */
  private static int position(int[] tasks, int taskId) {
    for (int k = 0; k < tasks.length; k++) {
      if (tasks[k] == taskId) {
        return k;
      }
    }
    return -1;
  }

  /** Particles {@code [t·N/p, (t+1)·N/p)}: balanced, N/p ± 1 per task. */
  static int[] initialPartition(int n, int p, int t) {
    int from = (int) ((long) t * n / p);
    int to = (int) ((long) (t + 1) * n / p);
    int[] out = new int[to - from];
    for (int k = 0; k < out.length; k++) {
      out[k] = from + k;
    }
    return out;
  }

  /** Tasks keep only the newest trajectory node: the resampler holds the tree. */
  private void headOnly() {
    for (int k = 0; k < particles.length; k++) {
      Particle p = particles[k];
      TrajectoryNode n = p.node();
      if (n != null && n.parent() != null) {
        particles[k] = new Particle(p.pose(), p.logWeight(), p.weightSum(), p.grid(),
            new TrajectoryNode(null, n.readingIndex(), n.stamp(), n.pose()));
      }
    }
  }

  /** Milliseconds the JVM's collectors have run so far. */
  private static long gcMillis() {
    long sum = 0;
    for (var gc : java.lang.management.ManagementFactory.getGarbageCollectorMXBeans()) {
      sum += Math.max(0, gc.getCollectionTime());
    }
    return sum;
  }

  @Override
  public void close() {
    subscriptions.forEach(ParticleTransport.Subscription::close);
    transport.close();
  }
}
