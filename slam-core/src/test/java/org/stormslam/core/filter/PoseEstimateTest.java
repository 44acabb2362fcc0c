package org.stormslam.core.filter;

import static org.junit.jupiter.api.Assertions.assertEquals;

import java.util.List;
import org.junit.jupiter.api.Test;
import org.stormslam.core.geometry.Pose2D;

class PoseEstimateTest {

  private static final double EPS = 1e-12;

  @Test
  void twoParticlesOnTheXAxis() {
    PoseEstimate e = PoseEstimate.of(
        List.of(new Pose2D(-1, 0, 0), new Pose2D(1, 0, 0)), new double[] {0.5, 0.5});
    assertEquals(0, e.mean().x(), EPS);
    assertEquals(0, e.mean().y(), EPS);
    assertEquals(0, e.mean().theta(), EPS);
    double[] c = e.covariance();
    assertEquals(9, c.length);
    assertEquals(1, c[0], EPS); // var x
    assertEquals(0, c[1], EPS);
    assertEquals(0, c[4], EPS); // var y
    assertEquals(0, c[8], EPS); // var theta
    assertEquals(1, e.majorSigma(), EPS);
    assertEquals(0, e.minorSigma(), EPS);
    assertEquals(0, Math.sin(e.majorAngle()), EPS); // along x (either direction)
  }

  @Test
  void theMajorAxisFollowsTheSpread() {
    PoseEstimate e = PoseEstimate.of(
        List.of(new Pose2D(3, -2, 0), new Pose2D(3, 2, 0)), new double[] {0.5, 0.5});
    assertEquals(3, e.mean().x(), EPS);
    assertEquals(4, e.covariance()[4], EPS);
    assertEquals(2, e.majorSigma(), EPS);
    assertEquals(0, Math.cos(e.majorAngle()), EPS); // along y
    // along the diagonal y = x: the eigenvector angle is ±π/4 mod π
    PoseEstimate d = PoseEstimate.of(
        List.of(new Pose2D(-1, -1, 0), new Pose2D(1, 1, 0)), new double[] {0.5, 0.5});
    assertEquals(Math.sqrt(2), d.majorSigma(), EPS);
    assertEquals(0, d.minorSigma(), 1e-7);
    assertEquals(1, Math.abs(Math.sin(2 * d.majorAngle())), EPS);
    assertEquals(1, d.covariance()[1], EPS);
    assertEquals(1, d.covariance()[3], EPS);
  }

  @Test
  void weightedMeanAndVariance() {
    // 0.75 at x = 0, 0.25 at x = 4: mean 1, var 0.75·1 + 0.25·9 = 3
    PoseEstimate e = PoseEstimate.of(
        List.of(new Pose2D(0, 0, 0.1), new Pose2D(4, 0, 0.1)), new double[] {0.75, 0.25});
    assertEquals(1, e.mean().x(), EPS);
    assertEquals(3, e.covariance()[0], EPS);
    assertEquals(0.1, e.mean().theta(), EPS);
    assertEquals(Math.sqrt(3), e.majorSigma(), EPS);
  }

  @Test
  void headingsAcrossPlusMinusPiAverageOnTheCircle() {
    // π − 0.1 and −π + 0.1: the circular mean is π (the linear one would be 0)
    PoseEstimate e = PoseEstimate.of(
        List.of(new Pose2D(0, 0, Math.PI - 0.1), new Pose2D(0, 0, -Math.PI + 0.1)),
        new double[] {0.5, 0.5});
    assertEquals(0, Pose2D.normalizeAngle(e.mean().theta() - Math.PI), EPS);
    assertEquals(0.01, e.covariance()[8], EPS); // deviations ±0.1, wrapped
  }

  @Test
  void headingCovarianceWithPosition() {
    // x and theta move together: cov(x, theta) = 0.5·(−1)(−0.2) + 0.5·(1)(0.2) = 0.2
    PoseEstimate e = PoseEstimate.of(
        List.of(new Pose2D(-1, 0, -0.2), new Pose2D(1, 0, 0.2)), new double[] {0.5, 0.5});
    assertEquals(0.2, e.covariance()[2], EPS);
    assertEquals(0.2, e.covariance()[6], EPS);
    assertEquals(0.04, e.covariance()[8], EPS);
  }
}
