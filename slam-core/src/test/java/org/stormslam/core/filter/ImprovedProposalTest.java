package org.stormslam.core.filter;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertNotEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import org.junit.jupiter.api.Test;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.map.MapUpdater;
import org.stormslam.core.map.PatchIds;
import org.stormslam.core.map.PatchedGrid;
import org.stormslam.core.matching.ScanMatcher;
import org.stormslam.core.motion.MotionModel;
import org.stormslam.core.random.CounterRng;
import org.stormslam.core.sensor.BeamSet;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.Scans;

class ImprovedProposalTest {

  private static final SlamConfig CONFIG = SlamConfig.defaults(); // ranges 0.01 m, 0.005 rad
  /** A ring laser of 20 m range at the robot's centre. */
  private static final LaserParams RING =
      new LaserParams(360, -Math.PI, Math.PI / 180, 0, 20, Pose2D.ZERO);
  private static final Pose2D TRUTH = new Pose2D(0.3, -0.2, 0.1);
  /** A motion noise so wide that the motion model's density is nearly flat over a few cm. */
  private static final Pose2D FLAT = new Pose2D(10, 10, 10);

  private final ScanMatcher matcher = new ScanMatcher(CONFIG);
  private final ImprovedProposal proposal =
      new ImprovedProposal(matcher, CONFIG.llsamplerange(), CONFIG.lasamplerange());

  /** A reading at the truth in the room [x0, x1] × [y0, y1], and the map it makes. */
  private record World(BeamSet scan, PatchedGrid map) {
    static World room(double x0, double y0, double x1, double y1) {
      float[] r = Scans.boxRoom(RING, TRUTH, x0, y0, x1, y1);
      BeamSet scan = new BeamSet(new LaserReading(0, Pose2D.ZERO, RING, r), CONFIG);
      PatchedGrid g = new PatchedGrid(CONFIG.delta(), -60, -10, 60, 10);
      MapUpdater.registerHits(g, scan, TRUTH, new PatchIds(0));
      return new World(scan, g);
    }
  }

  /** A corridor 2 m wide along x whose ends are beyond the laser's reach. */
  private static final World CORRIDOR = World.room(-50, -1, 50, 1);

  private ImprovedProposal.Draw draw(World w, Pose2D previous, Pose2D motion, Pose2D sigma,
      long key) {
    return proposal.draw(w.map(), w.scan(), TRUTH, previous, motion, sigma,
        new CounterRng(7, 1, key));
  }

  @Test
  void theWeightIsTheLogOfTheSummedTauOfTheSevenPoints() {
    Pose2D previous = new Pose2D(-0.7, -0.2, 0.1);
    Pose2D motion = new Pose2D(1.005, 0.002, 0.001);
    Pose2D sigma = new Pose2D(0.02, 0.01, 0.01);
    double l = CONFIG.llsamplerange();
    double a = CONFIG.lasamplerange();
    double[][] points = {{0, 0, 0}, {l, 0, 0}, {-l, 0, 0}, {0, l, 0}, {0, -l, 0}, {0, 0, a},
      {0, 0, -a}};
    double eta = 0;
    for (double[] o : points) {
      Pose2D x = new Pose2D(TRUTH.x() + o[0], TRUTH.y() + o[1], TRUTH.theta() + o[2]);
      eta += Math.exp(matcher.likelihood(CORRIDOR.map(), CORRIDOR.scan(), x)
          + MotionModel.logDensity(previous, motion, sigma, x));
    }
    assertEquals(Math.log(eta), draw(CORRIDOR, previous, motion, sigma, 0).logWeight(), 1e-9);
  }

  @Test
  void inACorridorTheDrawsSpreadMoreAlongItThanAcrossIt() {
    // A 1 cm step along the corridor slides endpoints along its walls, across it moves them off:
    // the outer points along x weigh more. Measured: variances 4.0e-5 along, 3.3e-5 across —
    // a spread of about half a centimetre, which the sample points (1 cm) bound.
    double[] var = spread(CORRIDOR, FLAT);
    assertTrue(var[0] > 1.1 * var[1], "var x " + var[0] + ", var y " + var[1]);
    assertTrue(var[0] < 1e-4 && var[1] < 1e-4, "at most llsamplerange²");
  }

  @Test
  void confidentOdometryNarrowsTheDraws() {
    // τ is the likelihood times the motion model's density: with 2 mm of motion noise the
    // outer points (1 cm off) weigh almost nothing
    double[] loose = spread(CORRIDOR, FLAT);
    double[] tight = spread(CORRIDOR, new Pose2D(0.002, 0.002, 0.001));
    assertTrue(tight[0] < loose[0] / 10 && tight[1] < loose[1] / 10,
        java.util.Arrays.toString(tight) + " vs " + java.util.Arrays.toString(loose));
  }

  /** Variances (x, y) of 4000 draws around the truth, the odometry predicting the truth. */
  private double[] spread(World w, Pose2D sigma) {
    int n = 4000;
    double[] s = new double[2];
    double[] s2 = new double[2];
    for (int k = 0; k < n; k++) {
      Pose2D p = draw(w, TRUTH, Pose2D.ZERO, sigma, k).pose();
      double[] e = {p.x() - TRUTH.x(), p.y() - TRUTH.y()};
      for (int c = 0; c < 2; c++) {
        s[c] += e[c];
        s2[c] += e[c] * e[c];
      }
    }
    return new double[] {s2[0] / n - (s[0] / n) * (s[0] / n), s2[1] / n - (s[1] / n) * (s[1] / n)};
  }

  @Test
  void theMotionModelPullsTheDrawsTowardsTheOdometry() {
    // along the corridor the reading cannot tell; the odometry says 1 cm further along x
    Pose2D ahead = new Pose2D(0.01, 0, 0);
    double mean = 0;
    int n = 2000;
    for (int k = 0; k < n; k++) {
      mean += draw(CORRIDOR, TRUTH, ahead, new Pose2D(0.01, 0.01, 0.01), k).pose().x() / n;
    }
    assertTrue(mean - TRUTH.x() > 0.002, "mean offset " + (mean - TRUTH.x()));
  }

  @Test
  void aDrawIsAPureFunctionOfTheRngKey() {
    Pose2D a = draw(CORRIDOR, TRUTH, Pose2D.ZERO, FLAT, 3).pose();
    assertEquals(a, draw(CORRIDOR, TRUTH, Pose2D.ZERO, FLAT, 3).pose());
    assertNotEquals(a, draw(CORRIDOR, TRUTH, Pose2D.ZERO, FLAT, 4).pose());
  }
}
