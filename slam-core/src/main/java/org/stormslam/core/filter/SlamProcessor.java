package org.stormslam.core.filter;

import java.util.ArrayList;
import java.util.Collections;
import java.util.HashMap;
import java.util.List;
import java.util.Locale;
import java.util.Map;
import java.util.Optional;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.map.MapBuilder;
import org.stormslam.core.map.OccupancyMap;
import org.stormslam.core.sensor.LaserReading;

/**
 * The serial filter: every reading in, in order; the gated ones run a full step over all
 * particles — the paper's serial baseline, and the reference the distributed topology must
 * equal bit for bit (it composes the same {@link ParticleUpdater} and {@link FilterStep}). The
 * particle updates of a step may run on several threads ({@link ParallelUpdate}); the result is
 * the same for any number.
 */
public final class SlamProcessor implements AutoCloseable {

  private final SlamConfig config;
  private final OdometryPairing pairing;
  private final UpdateGate gate;
  private final ParallelUpdate updater;
  private final FilterStep filterStep;
  private final int n;
  private Particle[] particles;
  private Pose2D previousOdometry;
  private long step;
  private int readingIndex = -1;
  private double lastNeff;
  private final List<StampedPose> odometry = new ArrayList<>();
  private final Map<Integer, LaserReading> processed = new HashMap<>();
  /** The readings not processed, while matchBetweenSigma is on: to match on the map at the end. */
  private final Map<Integer, LaserReading> between = new HashMap<>();
  private final MapBuilder published;

  /** A processor that updates the particles on the calling thread. */
  public SlamProcessor(SlamConfig config) {
    this(config, 1);
  }

  /** A processor whose particle updates run on {@code threads} threads (≥ 1); close it after. */
  public SlamProcessor(SlamConfig config, int threads) {
    this.config = config.validated();
    this.pairing = new OdometryPairing(this.config);
    this.gate = new UpdateGate(config);
    this.updater = new ParallelUpdate(this.config, threads);
    this.filterStep = new FilterStep(this.config);
    this.n = config.particles();
    this.published = new MapBuilder(this.config);
  }

  /** The outcome of one processed reading. */
  public record StepResult(StepReport report, int best, Pose2D bestPose, PoseEstimate estimate) {}

  /**
   * Feeds the next reading; a result when the gate let it through, else empty. A reading outside
   * the map's extent ({@link MapExtent}) is refused: an IllegalArgumentException naming it.
   */
  public Optional<StepResult> process(LaserReading given) {
    MapExtent.refusal(config, given).ifPresent(why -> {
      throw new IllegalArgumentException(String.format(Locale.ROOT, "reading %d at %.6f s: %s",
          readingIndex + 1, given.stamp(), why));
    });
    readingIndex++;
    LaserReading reading = pairing.pair(given);
    odometry.add(new StampedPose(reading.stamp(), reading.odometry()));
    if (!gate.accept(reading)) {
      if (config.matchBetweenSigma() > 0) {
        between.put(readingIndex, reading);
      }
      return Optional.empty();
    }
    long t0 = System.nanoTime();
    processed.put(readingIndex, reading);
    if (particles == null) {
      particles = new Particle[n];
      for (int i = 0; i < n; i++) {
        particles[i] = ParticleUpdater.initialParticle(config, reading.odometry());
      }
    }
    ParticleUpdater.Work work =
        updater.update(step, readingIndex, reading, previousOdometry, gate.motionNoise(), particles);
    long t1 = System.nanoTime();
    ParticleValue[] values = new ParticleValue[n];
    for (int i = 0; i < n; i++) {
      values[i] = particles[i].value(i);
    }
    FilterStep.Decision decision = filterStep.decide(step, values, false);
    if (decision.resampled()) {
      particles = descendants(particles, decision.parents());
    }
    long t2 = System.nanoTime();
    lastNeff = decision.neff();
    gate.matched(decision.bestPose());
    previousOdometry = reading.odometry();
    StepReport report =
        new StepReport(
            readingIndex,
            reading.stamp(),
            (t2 - t0) / 1e6,
            work.scoreEvaluations(),
            work.scanMatchNanos() / 1e6,
            work.mapUpdateNanos() / 1e6,
            (t2 - t1) / 1e6,
            decision.resampled(),
            decision.neff());
    step++;
    return Optional.of(
        new StepResult(report, decision.best(), decision.bestPose(), decision.estimate()));
  }

  /** The resampled particle set: parent {@code parents[j]} gives new particle j. */
  static Particle[] descendants(Particle[] old, int[] parents) {
    int[] copies = new int[old.length];
    for (int p : parents) {
      copies[p]++;
    }
    Particle[] next = new Particle[parents.length];
    for (int j = 0; j < parents.length; j++) {
      next[j] = old[parents[j]].descendant(copies[parents[j]] == 1);
    }
    return next;
  }

  /** Stops the update threads (a processor on one thread has none). */
  @Override
  public void close() {
    updater.close();
  }

  private void requireStarted() {
    if (particles == null) {
      throw new IllegalStateException("no reading processed yet");
    }
  }

  /** Processed readings so far. */
  public long steps() {
    return step;
  }

  public double lastNeff() {
    return lastNeff;
  }

  /** The particle with the largest weightSum now. */
  public Particle bestParticle() {
    requireStarted();
    double[] sums = new double[n];
    for (int i = 0; i < n; i++) {
      sums[i] = particles[i].weightSum;
    }
    return particles[Weights.best(sums)];
  }

  /** The current particles, in global index order (read-only use). */
  public List<Particle> particles() {
    requireStarted();
    return List.of(particles);
  }

  /**
   * A pose for every reading fed so far: the best particle's path through the tree at the
   * processed readings, odometry dead-reckoning from there in between (with matchBetweenSigma,
   * averaged with the readings' matches on the published map).
   */
  public List<StampedPose> trajectory() {
    TrajectoryNode leaf = bestParticle().node();
    Trajectories.Relocalizer relocalizer = null;
    if (config.matchBetweenSigma() > 0) {
      registerBestPath();
      relocalizer = new MapRelocalizer(published.grid(), config, between::get);
    }
    return Trajectories.assemble(odometry, leaf, config.calibrateOdometryScale(),
        config.blendDeadReckoning(), relocalizer, config.matchBetweenSigma());
  }

  /** The published map: the processed readings ray-traced along the best trajectory. */
  public OccupancyMap map() {
    registerBestPath();
    return published.grid().render(config.occThresh());
  }

  /** The published map's grid brought to the best trajectory (only what changed is traced). */
  private void registerBestPath() {
    List<Pose2D> poses = new ArrayList<>();
    List<LaserReading> readings = new ArrayList<>();
    for (TrajectoryNode node = bestParticle().node(); node != null; node = node.parent()) {
      poses.add(node.pose());
      readings.add(processed.get(node.readingIndex()));
    }
    Collections.reverse(poses);
    Collections.reverse(readings);
    published.register(poses, readings);
  }
}
