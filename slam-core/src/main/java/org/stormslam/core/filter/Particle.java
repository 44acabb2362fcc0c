package org.stormslam.core.filter;

import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.map.PatchedGrid;

/**
 * One hypothesis of the filter: a pose, its own map, its log-weight since the last resampling,
 * the cumulative log-weight {@code weightSum} that selects the best particle, and its node in
 * the trajectory tree. Mutable; owned by one thread.
 */
public final class Particle {

  Pose2D pose;
  double logWeight;
  double weightSum;
  PatchedGrid grid;
  TrajectoryNode node;

  public Particle(Pose2D pose, double logWeight, double weightSum, PatchedGrid grid,
      TrajectoryNode node) {
    this.pose = pose;
    this.logWeight = logWeight;
    this.weightSum = weightSum;
    this.grid = grid;
    this.node = node;
  }

  public Pose2D pose() {
    return pose;
  }

  public double logWeight() {
    return logWeight;
  }

  public double weightSum() {
    return weightSum;
  }

  public PatchedGrid grid() {
    return grid;
  }

  public TrajectoryNode node() {
    return node;
  }

  /** The values the resampler needs (never the map). */
  public ParticleValue value(int index) {
    return new ParticleValue(index, pose, logWeight, weightSum, node);
  }

  /**
   * A resampled descendant: same pose, map shared copy-on-write, log-weight reset, weightSum
   * carried over. With {@code takeOver} the map is handed over unshared (the parent is dropped
   * and this is its only descendant).
   */
  public Particle descendant(boolean takeOver) {
    return new Particle(pose, 0, weightSum, takeOver ? grid : grid.share(), node);
  }
}
