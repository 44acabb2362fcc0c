package org.stormslam.topology.step;

import com.esotericsoftware.kryo.Kryo;
import java.time.Duration;
import java.util.ArrayList;
import java.util.List;
import java.util.concurrent.BlockingQueue;
import java.util.concurrent.LinkedBlockingQueue;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.Particle;
import org.stormslam.core.filter.ParticleUpdater;
import org.stormslam.core.filter.ParticleValue;
import org.stormslam.core.filter.TrajectoryNode;
import org.stormslam.topology.broker.TransportException;
import org.stormslam.topology.kryo.SlamKryo;
import org.stormslam.topology.messages.ReadingMessage;
import org.stormslam.topology.messages.ReadyMessage;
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
  int[] indices = new int[0];
  Particle[] particles = new Particle[0];
  private long nextStep;

  private TaskPartition(String session, int taskId, int taskCount, SlamConfig config,
      ParticleUpdater updater, ParticleTransport transport, Duration timeout, StepEvents events) {
    this.session = session;
    this.taskId = taskId;
    this.taskCount = taskCount;
    this.config = config;
    this.updater = updater;
    this.transport = transport;
    this.timeout = timeout;
    this.events = events;
  }

  /** Joins session {@code session} as task {@code taskId} of {@code taskCount}. */
  public static TaskPartition open(String session, int taskId, int taskCount, SlamConfig config,
      ParticleUpdater updater, ParticleTransport.Opener opener, Duration timeout,
      StepEvents events) throws TransportException {
    ParticleTransport transport = opener.open(session, taskCount, timeout);
    TaskPartition p =
        new TaskPartition(session, taskId, taskCount, config, updater, transport, timeout, events);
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

  /** Whether {@code m} is the next reading of this session (older ones are stale). */
  public boolean expects(ReadingMessage m) {
    return m.session().equals(session) && m.step() >= nextStep;
  }

  /** Runs the step's particle updates; the values go to the resampler. */
  public TaskStepReport update(ReadingMessage m) {
    long gc0 = gcMillis();
    long t0 = System.nanoTime();
    if (m.step() == 0) {
      indices = initialPartition(config.particles(), taskCount, taskId);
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

  /** The step's reassignment; the answer is this task's ready. */
  public ReadyMessage migrate(long step) {
    long t0 = System.nanoTime();
    ParticleMigration.Result r = new ParticleMigration(this).run(step);
    headOnly();
    return new ReadyMessage(session, step, taskId, (System.nanoTime() - t0) / 1e6, r.bytesSent(),
        r.completed());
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
