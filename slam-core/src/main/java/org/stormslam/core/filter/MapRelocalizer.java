package org.stormslam.core.filter;

import java.util.Optional;
import java.util.function.IntFunction;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.map.PatchedGrid;
import org.stormslam.core.matching.ScanMatcher;
import org.stormslam.core.sensor.BeamSet;
import org.stormslam.core.sensor.LaserReading;

/**
 * Matches the scans of the readings between processed ones on the published map of the best
 * path (the processed readings ray-traced along it): the same hill climbing as a particle's
 * match, from the dead-reckoned pose. The serial core and the topology's map builder both use
 * it, on the same map, so their trajectories stay equal.
 */
public final class MapRelocalizer implements Trajectories.Relocalizer {

  /**
   * A match farther than this from its guess (m, rad) is not taken: the climb slid along a
   * corridor or into the next room. The guess is dead reckoning tied to matches on both sides,
   * at most half a linearUpdate (0.5 m by default) of travel from the nearer one.
   */
  static final double MAX_SHIFT = 0.3;

  private final PatchedGrid grid;
  private final SlamConfig config;
  private final IntFunction<LaserReading> scans;
  private final ScanMatcher matcher;

  /**
   * @param grid the map to match on (read, never written)
   * @param scans the reading of an index, paired as the filter took it; null where not kept
   */
  public MapRelocalizer(PatchedGrid grid, SlamConfig config, IntFunction<LaserReading> scans) {
    this.grid = grid;
    this.config = config;
    this.scans = scans;
    this.matcher = new ScanMatcher(config);
  }

  @Override
  public Optional<Pose2D> match(int readingIndex, Pose2D guess) {
    LaserReading scan = scans.apply(readingIndex);
    if (scan == null) {
      return Optional.empty();
    }
    ScanMatcher.Match m = matcher.match(grid, new BeamSet(scan, config), guess);
    if (!(m.score() > config.minimumScore())) {
      return Optional.empty();
    }
    Pose2D found = m.pose();
    if (Math.hypot(found.x() - guess.x(), found.y() - guess.y()) > MAX_SHIFT
        || Math.abs(Pose2D.normalizeAngle(found.theta() - guess.theta())) > MAX_SHIFT) {
      return Optional.empty();
    }
    return Optional.of(found);
  }

  /** Score evaluations so far (each costs about what one does in a particle's match). */
  public long evaluations() {
    return matcher.evaluations();
  }
}
