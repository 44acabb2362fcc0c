package org.stormslam.core.filter;

import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.map.MapUpdater;
import org.stormslam.core.map.PatchedGrid;
import org.stormslam.core.map.PatchIds;
import org.stormslam.core.matching.ScanMatcher;
import org.stormslam.core.matching.WindowSearch;
import org.stormslam.core.motion.MotionModel;
import org.stormslam.core.random.CounterRng;
import org.stormslam.core.sensor.BeamSet;
import org.stormslam.core.sensor.LaserReading;

/**
 * The per-particle part of a filter step — what a ScanMatcher task does for the particles it
 * owns: motion model, scan matching, weight, map update. Each particle's work depends only on
 * the particle, the reading and its global index, so any partition of the particles over tasks
 * gives the same result as the serial core, bit for bit.
 *
 * <p>The map update happens here, before resampling, not after it as in the reference: a
 * resampled copy of an updated particle equals an updated copy of the particle, and this way
 * maps never wait for the resampler.
 */
public final class ParticleUpdater {

  private final long seed;
  private final ScanMatcher matcher;
  private final SlamConfig config;
  private final PatchIds ids;
  private final ImprovedProposal proposal;
  private final WindowSearch search;

  public ParticleUpdater(SlamConfig config, PatchIds ids) {
    this.config = config;
    this.seed = config.seed();
    this.matcher = new ScanMatcher(config);
    this.ids = ids;
    this.proposal = config.improvedProposal()
        ? new ImprovedProposal(matcher, config.llsamplerange(), config.lasamplerange())
        : null;
    this.search = WindowSearch.enabled(config) ? new WindowSearch(config, matcher) : null;
  }
  /** The allocator of the patches this updater makes. */
  public PatchIds patchIds() {
    return ids;
  }


  /** What one call cost. */
  public record Work(long scoreEvaluations, long scanMatchNanos, long mapUpdateNanos) {}

  /**
   * A reading prepared for step {@code step}'s particles: its beams, and the window search's
   * coarse beams (null when there is no search or nothing to match yet). Read-only, so the
   * updaters of one step on several threads share one.
   */
  public record PreparedReading(LaserReading reading, BeamSet beams, BeamSet coarse) {}

  public PreparedReading prepare(long step, LaserReading reading) {
    return new PreparedReading(reading, new BeamSet(reading, config),
        search != null && step > 0 ? search.coarseBeams(reading) : null);
  }

  /**
   * Advances {@code particles[k]} (global index {@code indices[k]}) through processed reading
   * number {@code step}. On step 0 the particles only register the reading; afterwards they
   * move by the odometry since {@code previousOdometry} with noise {@code motionNoise}, match
   * and are weighted first.
   */
  public Work update(
      long step,
      int readingIndex,
      LaserReading reading,
      Pose2D previousOdometry,
      Pose2D motionNoise,
      int[] indices,
      Particle[] particles) {
    return update(step, readingIndex, prepare(step, reading), previousOdometry, motionNoise,
        indices, particles, ids);
  }

  /**
   * The same with the reading prepared by {@link #prepare} for this step, and the patches made
   * taken from {@code ids} instead of this updater's own allocator: one updater (its matcher's
   * memory warm) then serves one thread while the patch ids follow the particles.
   */
  public Work update(
      long step,
      int readingIndex,
      PreparedReading prepared,
      Pose2D previousOdometry,
      Pose2D motionNoise,
      int[] indices,
      Particle[] particles,
      PatchIds ids) {
    LaserReading reading = prepared.reading();
    BeamSet beams = prepared.beams();
    BeamSet coarse = prepared.coarse();
    long evaluationsBefore = matcher.evaluations();
    long matchNanos = 0;
    long mapNanos = 0;
    for (int k = 0; k < particles.length; k++) {
      Particle p = particles[k];
      long t0 = System.nanoTime();
      if (step > 0) {
        double l = move(p, beams, coarse, previousOdometry, reading.odometry(), motionNoise,
            new CounterRng(seed, step, indices[k]));
        p.logWeight += l;
        p.weightSum += l;
      }
      long t1 = System.nanoTime();
      MapUpdater.registerHits(p.grid, beams, p.pose, ids);
      p.node = new TrajectoryNode(p.node, readingIndex, reading.stamp(), p.pose);
      mapNanos += System.nanoTime() - t1;
      matchNanos += t1 - t0;
    }
    return new Work(matcher.evaluations() - evaluationsBefore, matchNanos, mapNanos);
  }

  /**
   * Moves {@code p} through the reading; returns its log-weight increment. Both proposals climb
   * from a motion-model sample, as the reference does: the random start lets the particles
   * explore the optima within the motion noise (climbing from the noiseless odometry prediction
   * instead, as Grisetti et al. do, lost Intel on two of four seeds: 1.3 and 1.5 m).
   */
  private double move(Particle p, BeamSet beams, BeamSet coarse, Pose2D previousOdometry,
      Pose2D odometry, Pose2D motionNoise, CounterRng rng) {
    Pose2D guess = MotionModel.sample(p.pose, previousOdometry, odometry, motionNoise, rng);
    ScanMatcher.Match match = matcher.match(p.grid, beams, guess);
    if (search != null && search.isPoor(match, beams)) {
      // the odometry may have lied by more than the climber's reach: search a window
      match = search.rematch(p.grid, beams, coarse, guess, match);
      if (config.correlativeAlongTravel() && search.isPoor(match, beams)) {
        match = search.rematchAlongTravel(p.grid, beams, coarse, p.pose,
            odometry.ominus(previousOdometry), match);
      }
    }
    if (proposal != null && match.score() > config.minimumScore()) {
      ImprovedProposal.Draw d = proposal.draw(p.grid, beams, match.pose(), p.pose,
          odometry.ominus(previousOdometry), motionNoise, rng);
      p.pose = d.pose();
      return d.logWeight();
    }
    // the reference's proposal, and the improved one's fallback when there is nothing to match
    p.pose = match.pose();
    return matcher.likelihood(p.grid, beams, p.pose);
  }

  /** A fresh particle at {@code pose} with an empty map covering the configured extent. */
  public static Particle initialParticle(SlamConfig config, Pose2D pose) {
    return new Particle(
        pose,
        0,
        0,
        new PatchedGrid(
            config.delta(), config.xmin(), config.ymin(), config.xmax(), config.ymax()),
        null);
  }
}
