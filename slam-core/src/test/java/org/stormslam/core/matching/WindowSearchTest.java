package org.stormslam.core.matching;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertSame;
import static org.junit.jupiter.api.Assertions.assertTrue;

import org.junit.jupiter.api.Test;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.map.MapUpdater;
import org.stormslam.core.map.PatchIds;
import org.stormslam.core.map.PatchedGrid;
import org.stormslam.core.sensor.BeamSet;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.Scans;

class WindowSearchTest {

  // A cluttered scene (posts, furniture): ranges of 1.5–5 m that jump from beam to beam, so the
  // score has no slope that leads a climber from a wrong heading to the right one.
  private static final SlamConfig CONFIG = Scans.config(Parameter.correlativeScore, 0.5);
  private static final Pose2D TRUTH = new Pose2D(0.3, -0.2, 0.1);
  private static final LaserParams RING =
      new LaserParams(360, -Math.PI, Math.PI / 180, 0, 20, Pose2D.ZERO);

  private static LaserReading reading() {
    float[] r = new float[RING.beamCount()];
    for (int i = 0; i < r.length; i++) {
      double u = Math.abs(Math.sin(i * 12.9898) * 43758.5453) % 1;
      r[i] = (float) (1.5 + 3.5 * u);
    }
    return new LaserReading(0, Pose2D.ZERO, RING, r);
  }

  private static PatchedGrid map(BeamSet scan) {
    PatchedGrid g = new PatchedGrid(CONFIG.delta(), -10, -10, 10, 10);
    MapUpdater.registerHits(g, scan, TRUTH, new PatchIds(0));
    return g;
  }

  private static final LaserReading READING = reading();
  private static final BeamSet SCAN = new BeamSet(READING, CONFIG);
  /** The map of the scan at the truth (the search only reads it). */
  private static final PatchedGrid MAP = map(SCAN);

  private final ScanMatcher matcher = new ScanMatcher(CONFIG);
  private final WindowSearch search = new WindowSearch(CONFIG, matcher);

  /** An in-place turn under-reported by 0.3 rad (17°), and 12 cm of translation error. */
  private static final Pose2D FAR_GUESS =
      new Pose2D(TRUTH.x() + 0.08, TRUTH.y() - 0.09, TRUTH.theta() - 0.3);

  private static double distance(Pose2D a, Pose2D b) {
    return Math.hypot(a.x() - b.x(), a.y() - b.y());
  }

  @Test
  void theHillClimberAloneCannotRecoverATurnThatIsThirtyStepsAway() {
    ScanMatcher.Match climbed = matcher.match(MAP, SCAN, FAR_GUESS);
    assertTrue(Math.abs(climbed.pose().theta() - TRUTH.theta()) > 0.1, climbed.toString());
  }

  @Test
  void aPoorClimbIsRematchedFromTheWindowAndEndsAtTheTruth() {
    ScanMatcher.Match climbed = matcher.match(MAP, SCAN, FAR_GUESS);
    assertTrue(search.isPoor(climbed, SCAN), climbed.toString());

    ScanMatcher.Match m =
        search.rematch(MAP, SCAN, search.coarseBeams(READING), FAR_GUESS, climbed);
    assertTrue(distance(m.pose(), TRUTH) < 0.01, m.toString());
    assertEquals(TRUTH.theta(), m.pose().theta(), 0.003, m.toString());
    assertTrue(m.score() > climbed.score());
    assertFalse(search.isPoor(m, SCAN), "the match at the truth is not poor");
  }

  @Test
  void theCoarseStageScoresEveryFourthBeamOnALatticeOfTwoCellsAndTheAngleOfTwoCellsAtFourMetres() {
    assertEquals(90, search.coarseBeams(READING).matchedBeams());
    // ±0.2 m in 0.1 m steps (5 × 5), ±0.8 rad in 0.025 rad steps (65)
    assertEquals(5 * 5 * 65, search.latticeSize());
    SlamConfig narrow = CONFIG.with(Parameter.correlativeLinearWindow, 0)
        .with(Parameter.correlativeAngularWindow, 0.05);
    assertEquals(5, new WindowSearch(narrow, new ScanMatcher(narrow)).latticeSize());
  }

  @Test
  void theBestLatticePoseIsWithinHalfAStepOfTheTruth() {
    Pose2D best = search.bestInWindow(MAP, search.coarseBeams(READING), FAR_GUESS);
    assertTrue(Math.abs(best.x() - TRUTH.x()) <= 0.05 + 1e-9, best.toString());
    assertTrue(Math.abs(best.y() - TRUTH.y()) <= 0.05 + 1e-9, best.toString());
    assertTrue(Math.abs(best.theta() - TRUTH.theta()) <= 0.0125 + 1e-9, best.toString());
  }

  @Test
  void aWindowThatHoldsNothingBetterKeepsTheOrdinaryClimb() {
    ScanMatcher.Match climbed = matcher.match(MAP, SCAN, TRUTH);
    assertSame(climbed, search.rematch(MAP, SCAN, search.coarseBeams(READING), TRUTH, climbed));
  }

  /** Where the particle was: the robot then backed up 0.8 m, and the odometry said forward. */
  private static final Pose2D BEFORE_REVERSING = TRUTH.oplus(new Pose2D(0.8, 0, 0));
  private static final Pose2D SIGN_LOST_TRAVEL = new Pose2D(0.8, 0.03, 0);
  private static final Pose2D SIGN_LOST_GUESS = BEFORE_REVERSING.oplus(SIGN_LOST_TRAVEL);

  @Test
  void travelReportedForwardsThatWentBackwardsIsFoundAlongTheLineOfTravel() {
    BeamSet coarse = search.coarseBeams(READING);
    ScanMatcher.Match climbed = matcher.match(MAP, SCAN, SIGN_LOST_GUESS);
    ScanMatcher.Match windowed = search.rematch(MAP, SCAN, coarse, SIGN_LOST_GUESS, climbed);
    assertTrue(search.isPoor(windowed, SCAN), "1.6 m is beyond the window: " + windowed);

    ScanMatcher.Match m = search.rematchAlongTravel(
        MAP, SCAN, coarse, BEFORE_REVERSING, SIGN_LOST_TRAVEL, windowed);
    assertTrue(distance(m.pose(), TRUTH) < 0.01, m.toString());
    assertEquals(TRUTH.theta(), m.pose().theta(), 0.003, m.toString());
    assertFalse(search.isPoor(m, SCAN));
  }

  @Test
  void travelWhoseReversalTheWindowAlreadyCoversHasNoLineToSearch() {
    // 5 cm ahead: backwards instead is 10 cm from the guess, inside its ±0.2 m window; and a
    // turn in place reports no travel at all
    Pose2D from = SIGN_LOST_GUESS.oplus(new Pose2D(-0.05, 0, 0));
    ScanMatcher.Match climbed = matcher.match(MAP, SCAN, SIGN_LOST_GUESS);
    long before = matcher.evaluations();
    assertSame(climbed, search.rematchAlongTravel(
        MAP, SCAN, search.coarseBeams(READING), from, new Pose2D(0.05, 0, 0), climbed));
    assertSame(climbed, search.rematchAlongTravel(
        MAP, SCAN, search.coarseBeams(READING), from, new Pose2D(0, 0, 1.2), climbed));
    assertEquals(before, matcher.evaluations());
  }

  @Test
  void onByDefaultAndOffAtZeroAsInTheReference() {
    assertTrue(WindowSearch.enabled(SlamConfig.defaults()));
    assertFalse(WindowSearch.enabled(CONFIG.with(Parameter.correlativeScore, 0)));
  }
}
