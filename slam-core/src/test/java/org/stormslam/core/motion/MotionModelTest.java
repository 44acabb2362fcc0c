package org.stormslam.core.motion;

import static org.junit.jupiter.api.Assertions.assertEquals;

import org.junit.jupiter.api.Test;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.random.CounterRng;

class MotionModelTest {

  private static final double EPS = 1e-15;

  /** srr 0.1, srt 0.2, str 0.1, stt 0.2: the ROS defaults. */
  private final MotionModel model = new MotionModel(0.1, 0.2, 0.1, 0.2);

  @Test
  void theConfigConstructorUsesTheFourParameters() {
    Pose2D d = new Pose2D(0.3, -0.4, 0.5);
    assertEquals(model.noiseSigmas(d), new MotionModel(SlamConfig.defaults()).noiseSigmas(d));
  }

  @Test
  void pureTranslationAlongX() {
    // x: srr·1 = 0.1; y: 0.3·srr·1 = 0.03; theta: srt·|(1,0)| = 0.2
    Pose2D s = model.noiseSigmas(new Pose2D(1, 0, 0));
    assertEquals(0.1, s.x(), EPS);
    assertEquals(0.03, s.y(), EPS);
    assertEquals(0.2, s.theta(), EPS);
  }

  @Test
  void backwardsTranslationAlongYUsesMagnitudes() {
    Pose2D s = model.noiseSigmas(new Pose2D(0, -2, 0));
    assertEquals(0.06, s.x(), EPS); // 0.3·srr·2
    assertEquals(0.2, s.y(), EPS); // srr·2
    assertEquals(0.4, s.theta(), EPS); // srt·2
  }

  @Test
  void pureRotation() {
    // x and y: str·0.5 = 0.05; theta: stt·0.5 = 0.1
    Pose2D s = model.noiseSigmas(new Pose2D(0, 0, -0.5));
    assertEquals(0.05, s.x(), EPS);
    assertEquals(0.05, s.y(), EPS);
    assertEquals(0.1, s.theta(), EPS);
  }

  @Test
  void theNamingTrapIsTheCodesMeaning() {
    // srt alone: rotation noise from translation; str alone: translation noise from rotation
    MotionModel srtOnly = new MotionModel(0, 1, 0, 0);
    assertEquals(new Pose2D(0, 0, 5), srtOnly.noiseSigmas(new Pose2D(3, 4, 0.7)));
    MotionModel strOnly = new MotionModel(0, 0, 1, 0);
    assertEquals(new Pose2D(0.7, 0.7, 0), strOnly.noiseSigmas(new Pose2D(3, 4, 0.7)));
  }

  @Test
  void withoutNoiseTheParticleFollowsTheOdometryExactly() {
    Pose2D prevOdom = new Pose2D(10, 5, 0.3);
    Pose2D odom = new Pose2D(10.4, 5.2, 0.1);
    Pose2D pose = new Pose2D(-2, 1, 2.5);
    Pose2D sampled =
        MotionModel.sample(pose, prevOdom, odom, Pose2D.ZERO, new CounterRng(1, 2, 3));
    assertEquals(pose.oplus(odom.ominus(prevOdom)), sampled);
  }

  @Test
  void theMotionIsTakenInThePreviousOdometryFrame() {
    // odometry: facing +y, drove 1 m forward; the particle faces +x, so it drives 1 m along +x
    Pose2D sampled = MotionModel.sample(Pose2D.ZERO, new Pose2D(0, 0, Math.PI / 2),
        new Pose2D(0, 1, Math.PI / 2), Pose2D.ZERO, new CounterRng(1, 2, 3));
    assertEquals(1, sampled.x(), 1e-12);
    assertEquals(0, sampled.y(), 1e-12);
    assertEquals(0, sampled.theta(), 1e-12);
  }

  @Test
  void theSampleIsAPureFunctionOfTheRngKey() {
    Pose2D sigma = new Pose2D(0.1, 0.2, 0.3);
    Pose2D a = MotionModel.sample(Pose2D.ZERO, Pose2D.ZERO, new Pose2D(1, 0, 0), sigma,
        new CounterRng(4, 5, 6));
    Pose2D b = MotionModel.sample(Pose2D.ZERO, Pose2D.ZERO, new Pose2D(1, 0, 0), sigma,
        new CounterRng(4, 5, 6));
    assertEquals(a, b);
  }

  @Test
  void theNoiseHasTheGivenStandardDeviations() {
    Pose2D odom = new Pose2D(1, 0, 0.2);
    Pose2D sigma = new Pose2D(0.1, 0.03, 0.2);
    int n = 40_000;
    double[] sum = new double[3];
    double[] sumSq = new double[3];
    double sumXy = 0;
    for (int i = 0; i < n; i++) {
      // particle and previous odometry at the origin facing +x: the noise is in world axes
      Pose2D p = MotionModel.sample(Pose2D.ZERO, Pose2D.ZERO, odom, sigma,
          new CounterRng(42, 1, i));
      double[] e = {p.x() - odom.x(), p.y() - odom.y(), p.theta() - odom.theta()};
      for (int k = 0; k < 3; k++) {
        sum[k] += e[k];
        sumSq[k] += e[k] * e[k];
      }
      sumXy += e[0] * e[1];
    }
    double[] s = {sigma.x(), sigma.y(), sigma.theta()};
    for (int k = 0; k < 3; k++) {
      double mean = sum[k] / n;
      double var = sumSq[k] / n - mean * mean;
      assertEquals(0, mean, 5 * s[k] / Math.sqrt(n), "mean of component " + k);
      // the sample variance has a standard error of σ²·sqrt(2/n)
      assertEquals(s[k] * s[k], var, 5 * s[k] * s[k] * Math.sqrt(2.0 / n),
          "variance of component " + k);
    }
    // independent components
    assertEquals(0, sumXy / n, 5 * s[0] * s[1] / Math.sqrt(n));
  }

  @Test
  void theLogDensityIsMinusHalfTheSquaredNoiseInSigmas() {
    Pose2D from = new Pose2D(1, 2, Math.PI / 2);
    Pose2D motion = new Pose2D(1, 0, 0);
    Pose2D sigma = new Pose2D(0.1, 0.2, 0.05);
    // the noiseless prediction: facing +y, 1 m forward
    assertEquals(0, MotionModel.logDensity(from, motion, sigma, new Pose2D(1, 3, Math.PI / 2)),
        1e-12);
    // 0.1 m further forward (one sigma in the motion's x), 0.4 m to the left (two in y),
    // 0.05 rad more turn (one in theta): −(1 + 4 + 1)/2
    assertEquals(-3, MotionModel.logDensity(from, motion, sigma,
        new Pose2D(0.6, 3.1, Math.PI / 2 + 0.05)), 1e-9);
    // a component without noise is left out
    assertEquals(-0.5, MotionModel.logDensity(from, motion, new Pose2D(0.1, 0, 0),
        new Pose2D(0.6, 3.1, Math.PI / 2 + 0.05)), 1e-9);
  }
}
