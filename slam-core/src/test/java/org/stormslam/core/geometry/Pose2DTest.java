package org.stormslam.core.geometry;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertTrue;

import org.junit.jupiter.api.Test;

class Pose2DTest {

  private static final double EPS = 1e-12;

  private static void assertPose(Pose2D expected, Pose2D actual, double eps) {
    assertEquals(expected.x(), actual.x(), eps, "x of " + actual);
    assertEquals(expected.y(), actual.y(), eps, "y of " + actual);
    assertEquals(0, Pose2D.normalizeAngle(expected.theta() - actual.theta()), eps,
        "theta of " + actual);
  }

  @Test
  void oplusOfAQuarterTurnMovesAlongTheNewHeading() {
    Pose2D facingNorth = new Pose2D(1, 2, Math.PI / 2);
    // one metre "forward" in the frame of a robot facing +y is one metre up in the world
    assertPose(new Pose2D(1, 3, Math.PI / 2), facingNorth.oplus(new Pose2D(1, 0, 0)), EPS);
    // one metre to its left is one metre towards -x
    assertPose(new Pose2D(0, 2, Math.PI / 2), facingNorth.oplus(new Pose2D(0, 1, 0)), EPS);
    // turning another quarter faces -x
    assertPose(new Pose2D(1, 2, -Math.PI), facingNorth.oplus(new Pose2D(0, 0, Math.PI / 2)),
        EPS);
  }

  @Test
  void fourQuarterTurnsAroundASquareReturnHome() {
    Pose2D p = Pose2D.ZERO;
    Pose2D side = new Pose2D(2, 0, Math.PI / 2);
    p = p.oplus(side);
    assertPose(new Pose2D(2, 0, Math.PI / 2), p, EPS);
    p = p.oplus(side);
    assertPose(new Pose2D(2, 2, Math.PI), p, EPS);
    p = p.oplus(side).oplus(side);
    assertPose(Pose2D.ZERO, p, 1e-12);
  }

  @Test
  void ominusExpressesAPoseInAnotherFrame() {
    Pose2D base = new Pose2D(1, 1, Math.PI / 2);
    // (1, 3) is two metres straight ahead of a robot at (1, 1) facing +y
    assertPose(new Pose2D(2, 0, 0), new Pose2D(1, 3, Math.PI / 2).ominus(base), EPS);
    // (0, 1) is one metre to its left
    assertPose(new Pose2D(0, 1, -Math.PI / 2), new Pose2D(0, 1, 0).ominus(base), EPS);
  }

  @Test
  void oplusAndOminusAreInverse() {
    double[][] cases = {
      {0, 0, 0, 1, 2, 3},
      {1.5, -2.25, 3.0, -0.5, 4.0, -3.1},
      {-10, 7, -Math.PI, 3, 3, Math.PI - 1e-9},
      {100.25, -42.5, 1.0, 99.0, -41.0, -2.5},
    };
    for (double[] c : cases) {
      Pose2D a = new Pose2D(c[0], c[1], c[2]);
      Pose2D b = new Pose2D(c[3], c[4], c[5]);
      assertPose(b, a.oplus(b.ominus(a)), 1e-12);
      assertPose(b, a.oplus(a.inverse().oplus(b)), 1e-12);
    }
  }

  @Test
  void inverseComposesToZero() {
    Pose2D a = new Pose2D(3, -4, 0.7);
    assertPose(Pose2D.ZERO, a.oplus(a.inverse()), EPS);
    assertPose(Pose2D.ZERO, a.inverse().oplus(a), EPS);
  }

  @Test
  void normalizeAngleWrapsIntoHalfOpenInterval() {
    assertEquals(-Math.PI, Pose2D.normalizeAngle(Math.PI), 0);
    assertEquals(-Math.PI, Pose2D.normalizeAngle(-Math.PI), 0);
    assertEquals(-Math.PI, Pose2D.normalizeAngle(3 * Math.PI), 1e-12);
    assertEquals(-Math.PI, Pose2D.normalizeAngle(-3 * Math.PI), 1e-12);
    assertEquals(0.5, Pose2D.normalizeAngle(0.5), 0);
    assertEquals(0.5, Pose2D.normalizeAngle(0.5 + 2 * Math.PI), 1e-12);
    assertEquals(Math.PI / 2, Pose2D.normalizeAngle(-3 * Math.PI / 2), 1e-12);
    assertEquals(0.25, Pose2D.normalizeAngle(0.25 + 1000 * 2 * Math.PI), 1e-9);
    assertEquals(-0.25, Pose2D.normalizeAngle(-0.25 - 1e6 * 2 * Math.PI), 1e-6);
  }

  @Test
  void normalizeAngleStaysInRangeForManyInputs() {
    for (double a = -1e4; a < 1e4; a += 0.37) {
      double w = Pose2D.normalizeAngle(a);
      assertTrue(w >= -Math.PI && w < Math.PI, a + " wrapped to " + w);
      assertEquals(0, Math.sin(w - a), 1e-9, "same direction as " + a);
      assertEquals(1, Math.cos(w - a), 1e-9, "same direction as " + a);
    }
  }

  @Test
  void finiteness() {
    assertTrue(new Pose2D(1, 2, 3).isFinite());
    assertFalse(new Pose2D(Double.NaN, 0, 0).isFinite());
    assertFalse(new Pose2D(0, Double.POSITIVE_INFINITY, 0).isFinite());
    assertFalse(new Pose2D(0, 0, Double.NEGATIVE_INFINITY).isFinite());
  }
}
