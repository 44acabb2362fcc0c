package org.stormslam.topology.bolts;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.KryoException;
import java.lang.management.GarbageCollectorMXBean;
import java.lang.management.ManagementFactory;
import java.util.ArrayList;
import java.util.HashMap;
import java.util.HashSet;
import java.util.List;
import java.util.Map;
import java.util.Set;
import java.util.concurrent.BlockingQueue;
import java.util.concurrent.LinkedBlockingQueue;
import java.util.concurrent.TimeUnit;
import org.apache.storm.task.OutputCollector;
import org.apache.storm.task.TopologyContext;
import org.apache.storm.topology.OutputFieldsDeclarer;
import org.apache.storm.topology.base.BaseRichBolt;
import org.apache.storm.tuple.Fields;
import org.apache.storm.tuple.Tuple;
import org.apache.storm.tuple.Values;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.Particle;
import org.stormslam.core.filter.ParticleUpdater;
import org.stormslam.core.filter.ParticleValue;
import org.stormslam.core.filter.TrajectoryNode;
import org.stormslam.core.map.PatchIds;
import org.stormslam.core.map.PatchedGrid;
import org.stormslam.core.map.PatchedGrid.PlacedPatch;
import org.stormslam.topology.Streams;
import org.stormslam.topology.TopologySettings;
import org.stormslam.topology.broker.ReassignmentTransport;
import org.stormslam.topology.broker.Subscription;
import org.stormslam.topology.broker.TransportException;
import org.stormslam.topology.kryo.SlamKryo;
import org.stormslam.topology.messages.AssignmentMessage;
import org.stormslam.topology.messages.MapTransferMessage;
import org.stormslam.topology.messages.ParticleValuesMessage;
import org.stormslam.topology.messages.ReadingMessage;
import org.stormslam.topology.messages.ReadyMessage;
import org.stormslam.topology.messages.TaskStepReport;

/**
 * One ScanMatcher task: owns a partition of the particles with their maps. Per reading it runs
 * the core's {@link ParticleUpdater} on its particles, reports their values to the resampler,
 * then takes part in the reassignment — waits for the assignment broadcast, sends the maps of
 * its particles that move to their new tasks, receives the ones that move in — and reports
 * ready to the dispatcher.
 *
 * <p>Broker consumer threads only put bytes into this task's queues; particles and the
 * collector are touched on the executor thread alone. Every wait is bounded by the step
 * timeout; what happens then is in {@link #exchange}.
 */
public final class ScanMatcherBolt extends BaseRichBolt {

  private static final Logger LOG = LoggerFactory.getLogger(ScanMatcherBolt.class);

  private transient OutputCollector collector;
  private transient TopologySettings settings;
  private transient SlamConfig config;
  private transient int taskId;
  private transient int taskCount;
  private transient Kryo kryo;
  private transient ParticleUpdater updater;
  private transient PatchIds ids;
  private transient Counters counters;
  private transient Session session;
  private transient long silentFromStep;

  /**
   * Fault injection, for tests and drills: {@code "T:S"} makes ScanMatcher task T stop
   * answering from step S on, as a hung or dead worker would.
   */
  public static final String SILENT_TASK = "stormslam.fault.silent.task";

  @Override
  public void prepare(Map<String, Object> conf, TopologyContext context, OutputCollector out) {
    this.collector = out;
    this.settings = TopologySettings.fromStormConf(conf);
    this.config = settings.slam();
    this.taskId = context.getThisTaskIndex();
    this.taskCount = context.getComponentTasks(context.getThisComponentId()).size();
    this.kryo = SlamKryo.create();
    // patch ids are unique across tasks: namespace 0 is the serial core's, task t uses t + 1
    this.ids = new PatchIds(taskId + 1);
    this.updater = new ParticleUpdater(config, ids);
    this.counters = new Counters(context, "scanmatcher." + taskId,
        "stale", "undecodable", "timeouts", "substituted");
    this.silentFromStep = Long.MAX_VALUE;
    Object fault = conf.get(SILENT_TASK);
    if (fault instanceof String f && f.startsWith(taskId + ":")) {
      silentFromStep = Long.parseLong(f.substring(f.indexOf(':') + 1));
      LOG.warn("task {}: fault injection: silent from step {}", taskId, silentFromStep);
    }
  }

  /** The particles of one session on this task, and its broker endpoints. */
  private static final class Session implements AutoCloseable {
    final String id;
    final ReassignmentTransport transport;
    final BlockingQueue<byte[]> assignments = new LinkedBlockingQueue<>();
    final BlockingQueue<byte[]> inbox = new LinkedBlockingQueue<>();
    final List<Subscription> subscriptions = new ArrayList<>();
    int[] indices = new int[0];
    Particle[] particles = new Particle[0];
    long nextStep;

    Session(String id, ReassignmentTransport transport) {
      this.id = id;
      this.transport = transport;
    }

    @Override
    public void close() {
      subscriptions.forEach(Subscription::close);
      transport.close();
    }
  }

  @Override
  public void execute(Tuple t) {
    ReadingMessage m = (ReadingMessage) t.getValueByField(Streams.MESSAGE);
    if (session == null || !session.id.equals(m.session())) {
      if (m.step() != 0) {
        counters.inc("stale");
        return;
      }
      if (!startSession(m.session())) {
        return;
      }
    }
    if (m.step() < session.nextStep) {
      counters.inc("stale");
      return;
    }
    if (m.step() >= silentFromStep) {
      return;
    }
    step(m);
  }

  private boolean startSession(String id) {
    if (session != null) {
      session.close();
      session = null;
    }
    try {
      ReassignmentTransport transport =
          ReassignmentTransport.open(settings.amqpUrl(), id, taskCount, settings.stepTimeout());
      Session s = new Session(id, transport);
      s.subscriptions.add(transport.subscribeAssignments(s.assignments));
      s.subscriptions.add(transport.subscribeTask(taskId, s.inbox));
      session = s;
      return true;
    } catch (TransportException e) {
      LOG.error("task {}: cannot serve session {}: {}", taskId, id, e.getMessage());
      return false;
    }
  }

  private void step(ReadingMessage m) {
    long gc0 = gcMillis();
    long t0 = System.nanoTime();
    if (m.step() == 0) {
      session.indices = initialPartition(config.particles(), taskCount, taskId);
      session.particles = new Particle[session.indices.length];
      for (int k = 0; k < session.particles.length; k++) {
        session.particles[k] =
            ParticleUpdater.initialParticle(config, m.reading().odometry());
      }
    }
    session.nextStep = m.step() + 1;
    ParticleUpdater.Work work = updater.update(m.step(), m.readingIndex(), m.reading(),
        m.previousOdometry(), m.motionNoise(), session.indices, session.particles);
    double computeMs = (System.nanoTime() - t0) / 1e6;
    List<ParticleValue> values = new ArrayList<>(session.particles.length);
    List<long[]> patchIds = new ArrayList<>(session.particles.length);
    for (int k = 0; k < session.particles.length; k++) {
      Particle p = session.particles[k];
      values.add(p.value(session.indices[k]));
      patchIds.add(p.grid().patchIds());
    }
    collector.emit(Streams.REPORTS, new Values(new TaskStepReport(session.id, m.step(), taskId,
        values, patchIds, work.scoreEvaluations(), work.scanMatchNanos() / 1e6,
        work.mapUpdateNanos() / 1e6, computeMs, gcMillis() - gc0)));
    long t1 = System.nanoTime();
    Exchange x = exchange(m.step());
    collector.emit(Streams.READY, new Values(new ReadyMessage(session.id, m.step(), taskId,
        (System.nanoTime() - t1) / 1e6, x.bytesSent, x.completed)));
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

  private record Exchange(long bytesSent, boolean completed) {}

  /**
   * The reassignment of step {@code step}. The assignment is awaited for two step timeouts
   * (the resampler gives up on silent tasks after one, and still assigns); the maps and values
   * moving in, for one more. Recovery on timeout: without the assignment the task keeps its
   * particles as they are; a particle that was to move in but did not arrive is replaced by a
   * copy of the heaviest particle the task has (both counted and logged), so the task always
   * leaves the step with its share of particles.
   */
  private Exchange exchange(long step) {
    long timeout = settings.stepTimeout().toNanos();
    AssignmentMessage a = awaitAssignment(step, System.nanoTime() + 2 * timeout);
    long deadline = System.nanoTime() + timeout;
    if (a == null) {
      counters.inc("timeouts");
      LOG.warn("task {}: no assignment for step {} of {} within {}: particles kept",
          taskId, step, session.id, settings.stepTimeout());
      headOnly();
      return new Exchange(0, false);
    }
    if (!a.resampled()) {
      headOnly();
      return new Exchange(0, true);
    }
    int[] taskOf = a.taskOfParticle();
    int[] parentOf = a.parentOfParticle();
    Map<Integer, Integer> localOf = new HashMap<>();
    for (int k = 0; k < session.indices.length; k++) {
      localOf.put(session.indices[k], k);
    }
    int[] descendants = new int[config.particles()];
    for (int parent : parentOf) {
      descendants[parent]++;
    }
    long bytesSent = 0;
    boolean completed = true;
    Map<Integer, List<PlacedPatch>> exported = new HashMap<>();
    List<Integer> mine = new ArrayList<>();
    Set<Integer> incoming = new HashSet<>();
    for (int j = 0; j < taskOf.length; j++) {
      Integer local = localOf.get(parentOf[j]);
      if (taskOf[j] == taskId) {
        mine.add(j);
        if (local == null) {
          incoming.add(j);
        }
      } else if (local != null) {
        List<PlacedPatch> patches = exported.computeIfAbsent(parentOf[j],
            k -> session.particles[local].grid().export());
        try {
          bytesSent += sendMap(step, taskOf[j], j, patches, a.missingPatches(j));
        } catch (TransportException e) {
          completed = false;
          LOG.warn("task {}: map of particle {} to task {} not sent: {}",
              taskId, j, taskOf[j], e.getMessage());
        }
      }
    }
    Map<Integer, ParticleValue> values = new HashMap<>();
    Map<Integer, MapTransferMessage> maps = new HashMap<>();
    awaitIncoming(step, incoming, values, maps, deadline);
    Map<Long, PlacedPatch> held = incoming.isEmpty() ? Map.of() : heldPatches();
    int[] indices = new int[mine.size()];
    Particle[] particles = new Particle[mine.size()];
    List<Integer> substitutes = new ArrayList<>();
    for (int k = 0; k < indices.length; k++) {
      int j = mine.get(k);
      indices[k] = j;
      Integer local = localOf.get(parentOf[j]);
      if (local != null) {
        particles[k] = session.particles[local].descendant(
            descendants[parentOf[j]] == 1 && !exported.containsKey(parentOf[j]));
      } else if (values.containsKey(j) && maps.containsKey(j)) {
        particles[k] = arrived(values.get(j), maps.get(j), held);
      }
      if (particles[k] == null) {
        substitutes.add(k);
      }
    }
    if (!substitutes.isEmpty()) {
      completed = false;
      substitute(step, indices, particles, substitutes);
    }
    session.indices = indices;
    session.particles = particles;
    headOnly();
    return new Exchange(bytesSent, completed);
  }

  private AssignmentMessage awaitAssignment(long step, long deadline) {
    while (true) {
      byte[] bytes = poll(session.assignments, deadline);
      if (bytes == null) {
        return null;
      }
      try {
        AssignmentMessage a = SlamKryo.decode(kryo, bytes, AssignmentMessage.class);
        if (a.session().equals(session.id) && a.step() == step) {
          return a;
        }
        counters.inc("stale");
      } catch (KryoException e) {
        counters.inc("undecodable");
        LOG.warn("task {}: undecodable assignment: {}", taskId, e.getMessage());
      }
    }
  }

  private long sendMap(long step, int destination, int j, List<PlacedPatch> patches,
      long[] missing) throws TransportException {
    Set<Long> wanted = new HashSet<>();
    for (long id : missing) {
      wanted.add(id);
    }
    List<PlacedPatch> send = new ArrayList<>();
    long[] all = new long[patches.size()];
    for (int k = 0; k < all.length; k++) {
      PlacedPatch pp = patches.get(k);
      all[k] = pp.patch().id();
      if (wanted.contains(all[k])) {
        send.add(pp);
      }
    }
    byte[] bytes = SlamKryo.encode(kryo,
        new MapTransferMessage(session.id, step, destination, j, send, all));
    session.transport.sendToTask(destination, bytes);
    return bytes.length;
  }

  /** Waits for the values (from the resampler) and maps (from their tasks) of {@code incoming}. */
  private void awaitIncoming(long step, Set<Integer> incoming, Map<Integer, ParticleValue> values,
      Map<Integer, MapTransferMessage> maps, long deadline) {
    while (values.size() + maps.size() < 2 * incoming.size()) {
      byte[] bytes = poll(session.inbox, deadline);
      if (bytes == null) {
        return;
      }
      Object o;
      try {
        // the inbox carries two types: decode with the same checks, then tell them apart
        o = SlamKryo.decode(kryo, bytes, Object.class);
      } catch (KryoException e) {
        counters.inc("undecodable");
        LOG.warn("task {}: undecodable message: {}", taskId, e.getMessage());
        continue;
      }
      if (o instanceof MapTransferMessage t && t.session().equals(session.id)
          && t.step() == step && t.destinationTask() == taskId
          && incoming.contains(t.particleIndex())) {
        maps.putIfAbsent(t.particleIndex(), t);
      } else if (o instanceof ParticleValuesMessage v && v.session().equals(session.id)
          && v.step() == step && v.taskId() == taskId) {
        for (ParticleValue value : v.values()) {
          if (incoming.contains(value.index())) {
            values.putIfAbsent(value.index(), value);
          }
        }
      } else {
        counters.inc("stale");
      }
    }
  }

  /** Every patch this task's particles hold now, by id. */
  private Map<Long, PlacedPatch> heldPatches() {
    Map<Long, PlacedPatch> held = new HashMap<>();
    for (Particle p : session.particles) {
      for (PlacedPatch pp : p.grid().placedPatches()) {
        held.putIfAbsent(pp.patch().id(), pp);
      }
    }
    return held;
  }

  /** The particle that moved in, or null when its map cannot be completed here. */
  private Particle arrived(ParticleValue v, MapTransferMessage m, Map<Long, PlacedPatch> held) {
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
    return new Particle(v.pose(), 0, v.weightSum(), grid, v.node());
  }

  private void substitute(long step, int[] indices, Particle[] particles, List<Integer> missing) {
    Particle heaviest = null;
    for (Particle p : particles) {
      if (p != null && (heaviest == null || p.weightSum() > heaviest.weightSum())) {
        heaviest = p;
      }
    }
    for (Particle p : session.particles) {
      if (heaviest == null || p.weightSum() > heaviest.weightSum()) {
        heaviest = p;
      }
    }
    for (int k : missing) {
      counters.inc("substituted");
      LOG.warn("task {}: particle {} did not arrive for step {} of {}: substituted",
          taskId, indices[k], step, session.id);
      particles[k] = heaviest.descendant(false);
    }
  }

  /** Tasks keep only the newest trajectory node: the resampler holds the tree. */
  private void headOnly() {
    for (int k = 0; k < session.particles.length; k++) {
      Particle p = session.particles[k];
      TrajectoryNode n = p.node();
      if (n != null && n.parent() != null) {
        session.particles[k] = new Particle(p.pose(), p.logWeight(), p.weightSum(), p.grid(),
            new TrajectoryNode(null, n.readingIndex(), n.stamp(), n.pose()));
      }
    }
  }

  private static byte[] poll(BlockingQueue<byte[]> queue, long deadline) {
    long wait = deadline - System.nanoTime();
    try {
      return wait <= 0 ? queue.poll() : queue.poll(wait, TimeUnit.NANOSECONDS);
    } catch (InterruptedException e) {
      Thread.currentThread().interrupt();
      return null;
    }
  }

  private static long gcMillis() {
    long sum = 0;
    for (GarbageCollectorMXBean gc : ManagementFactory.getGarbageCollectorMXBeans()) {
      sum += Math.max(0, gc.getCollectionTime());
    }
    return sum;
  }

  @Override
  public void cleanup() {
    if (session != null) {
      session.close();
    }
  }

  @Override
  public void declareOutputFields(OutputFieldsDeclarer d) {
    d.declareStream(Streams.REPORTS, new Fields(Streams.MESSAGE));
    d.declareStream(Streams.READY, new Fields(Streams.MESSAGE));
  }
}
