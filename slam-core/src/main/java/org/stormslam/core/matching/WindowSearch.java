package org.stormslam.core.matching;

import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.map.PatchedGrid;
import org.stormslam.core.sensor.BeamSet;
import org.stormslam.core.sensor.LaserReading;

/**
 * A correlative search over a window around the motion-model guess, for the matches GMapping's
 * hill climber cannot reach: it starts with 0.05 rad steps and only moves while the score
 * improves, so when the odometry under-reports an in-place turn by 20–30° it climbs into the
 * nearest wrong optimum (or nowhere) and the map is lost. In the spirit of Olson's correlative
 * scan matching and Cartographer's real-time correlative matcher, this scores every pose of a
 * coarse lattice over the window (on a subset of the beams), then climbs from the best one with
 * every beam; the better of that climb and the ordinary one wins.
 *
 * <p>Not in the reference: on by default, {@code correlativeScore: 0} turns it off. It runs
 * only when the ordinary climb is poor — it scored below {@code correlativeScore} times the
 * number of matched beams — which is about 1% of the matches on the clean ACES log and about
 * 14% with half of every in-place turn left out of the odometry. The lattice step is two map
 * cells in x and y, so the true pose is within a cell of a lattice pose in each axis, where the
 * score's (2·kernelSize+1)² correspondence window still finds the walls; in theta it is the
 * angle that moves a 4 m beam's endpoint by two cells.
 *
 * <p>Uses its {@link ScanMatcher} and so, like it, one thread.
 */
public final class WindowSearch {

  /** The coarse stage scores every COARSE_STRIDE-th matched beam. */
  private static final int COARSE_STRIDE = 4;
  /** Range (m) of the beam whose endpoint one angular lattice step moves by one linear step. */
  private static final double LATTICE_RANGE = 4.0;

  private final SlamConfig config;
  private final ScanMatcher matcher;
  private final double poorFraction;
  private final double goodFraction;
  private final int linearSteps;
  private final int angularSteps;
  private final double linearStep;
  private final double angularStep;

  /** A search with the window of {@code config}; {@code matcher} climbs from its best pose. */
  public WindowSearch(SlamConfig config, ScanMatcher matcher) {
    this.config = config;
    this.matcher = matcher;
    this.poorFraction = config.correlativeScore();
    this.goodFraction = (1 + poorFraction) / 2;
    this.linearStep = 2 * config.delta();
    this.angularStep = linearStep / LATTICE_RANGE;
    this.linearSteps = (int) Math.floor(config.correlativeLinearWindow() / linearStep + 1e-9);
    this.angularSteps = (int) Math.floor(config.correlativeAngularWindow() / angularStep + 1e-9);
  }

  /** Whether the configuration asks for the search at all. */
  public static boolean enabled(SlamConfig config) {
    return config.correlativeScore() > 0;
  }

  /** The beams of {@code reading} that the coarse stage scores: every fourth matched beam. */
  public BeamSet coarseBeams(LaserReading reading) {
    int lskip = Math.min((config.lskip() + 1) * COARSE_STRIDE - 1, (int) Parameter.lskip.max());
    return new BeamSet(reading, config.with(Parameter.lskip, lskip));
  }

  /** Poses of the lattice that {@link #bestInWindow} scores. */
  public int latticeSize() {
    return (2 * linearSteps + 1) * (2 * linearSteps + 1) * (2 * angularSteps + 1);
  }

  /** Whether {@code climbed}, a match of {@code beams}, is poor enough to search the window. */
  public boolean isPoor(ScanMatcher.Match climbed, BeamSet beams) {
    return climbed.score() < poorFraction * beams.matchedBeams();
  }

  /**
   * The lattice pose around {@code guess} where {@code coarse} scores best (the guess itself
   * on a tie, then the first in x, y, theta order): deterministic, no randomness.
   */
  public Pose2D bestInWindow(PatchedGrid grid, BeamSet coarse, Pose2D guess) {
    return bestInWindow(grid, coarse, guess, Double.NEGATIVE_INFINITY).pose();
  }

  private record Scored(Pose2D pose, double score) {}

  /** The best lattice pose around {@code guess}, or null if none scores above {@code floor}. */
  private Scored bestInWindow(PatchedGrid grid, BeamSet coarse, Pose2D guess, double floor) {
    double best = matcher.score(grid, coarse, guess.x(), guess.y(), guess.theta());
    Pose2D bestPose = best > floor ? guess : null;
    best = Math.max(best, floor);
    for (int i = -linearSteps; i <= linearSteps; i++) {
      double x = guess.x() + i * linearStep;
      for (int j = -linearSteps; j <= linearSteps; j++) {
        double y = guess.y() + j * linearStep;
        for (int k = -angularSteps; k <= angularSteps; k++) {
          double t = guess.theta() + k * angularStep;
          double s = matcher.scoreAbove(grid, coarse, x, y, t, best);
          if (s > best) {
            best = s;
            bestPose = new Pose2D(x, y, Pose2D.normalizeAngle(t));
          }
        }
      }
    }
    return bestPose == null ? null : new Scored(bestPose, best);
  }

  /**
   * The better of {@code climbed} (the ordinary climb from {@code guess}) and a climb from the
   * best pose of the window, scored with {@code coarse} first and then {@code beams}.
   */
  public ScanMatcher.Match rematch(PatchedGrid grid, BeamSet beams, BeamSet coarse, Pose2D guess,
      ScanMatcher.Match climbed) {
    Pose2D start = bestInWindow(grid, coarse, guess);
    if (start.equals(guess)) {
      return climbed;
    }
    ScanMatcher.Match m = matcher.match(grid, beams, start);
    return m.score() > climbed.score() ? m : climbed;
  }

  /**
   * For a match still poor after {@link #rematch}: the windows along the line of the travel
   * the odometry reported, {@code travel} from {@code from} (in its frame, the motion model's
   * noise left out: a turn in place is no travel, however its sample scatters), back to as far
   * behind {@code from} as the odometry said it went ahead, searched for a match better than
   * {@code matched} that is good: it scores at least halfway from {@code correlativeScore} to
   * every beam. Odometry that lost its sign while reversing, wheels that spun, or a reading
   * logged late all report travel along the heading that the robot did not make (or made the
   * other way), farther than one window reaches.
   */
  public ScanMatcher.Match rematchAlongTravel(PatchedGrid grid, BeamSet beams, BeamSet coarse,
      Pose2D from, Pose2D travel, ScanMatcher.Match matched) {
    double length = Math.hypot(travel.x(), travel.y());
    double spacing = (2 * linearSteps + 1) * linearStep;
    Scored best = null;
    for (double s = length - spacing; s > -length - spacing / 2; s -= spacing) {
      double f = s / length;
      Pose2D centre = from.oplus(new Pose2D(travel.x() * f, travel.y() * f, travel.theta()));
      Scored b = bestInWindow(grid, coarse, centre, best == null ? Double.NEGATIVE_INFINITY
          : best.score());
      if (b != null) {
        best = b;
      }
    }
    if (best == null) {
      return matched;
    }
    ScanMatcher.Match m = matcher.match(grid, beams, best.pose());
    // a jump this far is taken only to a good match, halfway from poor to perfect: the jumps
    // that undo a lost sign on Intel score 0.8–0.95 of the matched beams, and one to 0.52, merely
    // not poor, put ACES with 5% scale error at 0.101 m (seed 4; 0.088 without it)
    return m.score() > matched.score() && m.score() >= goodFraction * beams.matchedBeams()
        ? m : matched;
  }
}
