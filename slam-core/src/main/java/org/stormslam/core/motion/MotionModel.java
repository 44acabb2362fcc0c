package org.stormslam.core.motion;

import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.random.CounterRng;

/**
 * GMapping's odometry motion model: the odometry motion since the previous processed reading,
 * expressed in the previous odometry frame, perturbed by zero-mean Gaussian noise, then composed
 * onto the particle's pose. The noise of one small motion has a standard deviation that is a
 * linear sum of the motion's magnitudes ({@link #noiseSigmas}).
 *
 * <p>Naming trap kept on purpose: as in GMapping's code (not its header comments) {@code srt}
 * scales rotation noise by translation and {@code str} translation noise by rotation. Users'
 * tuned values assume the code's meaning.
 */
public final class MotionModel {

  private final double srr;
  private final double srt;
  private final double str;
  private final double stt;

  public MotionModel(SlamConfig config) {
    this(config.srr(), config.srt(), config.str(), config.stt());
  }

  public MotionModel(double srr, double srt, double str, double stt) {
    this.srr = srr;
    this.srt = srt;
    this.str = str;
    this.stt = stt;
  }

  /** Standard deviations (x, y, theta) of the noise for the motion {@code d}. */
  public Pose2D noiseSigmas(Pose2D d) {
    double ax = Math.abs(d.x());
    double ay = Math.abs(d.y());
    double at = Math.abs(d.theta());
    double sxy = 0.3 * srr;
    return new Pose2D(
        srr * ax + str * at + sxy * ay,
        srr * ay + str * at + sxy * ax,
        stt * at + srt * Math.sqrt(d.x() * d.x() + d.y() * d.y()));
  }

  /**
   * Draws a new pose for a particle at {@code pose} given the odometry moved from
   * {@code previousOdometry} to {@code odometry}, with noise of standard deviations
   * {@code sigma} (x, y, theta; see {@code UpdateGate#motionNoise}). Draws one Gaussian from
   * {@code rng} per component with a nonzero sigma, in the order x, y, theta.
   */
  public static Pose2D sample(
      Pose2D pose, Pose2D previousOdometry, Pose2D odometry, Pose2D sigma, CounterRng rng) {
    Pose2D d = odometry.ominus(previousOdometry);
    Pose2D noisy =
        new Pose2D(
            d.x() + rng.gaussian(sigma.x()),
            d.y() + rng.gaussian(sigma.y()),
            d.theta() + rng.gaussian(sigma.theta()));
    return pose.oplus(noisy);
  }

  /**
   * Log of the density, up to a constant, of {@link #sample} taking a particle from {@code from}
   * to {@code to} when the odometry moved by {@code motion} (in the previous odometry frame) with
   * noise of standard deviations {@code sigma}: the noise it would have drawn is
   * (to ⊖ from) − motion; components with a zero sigma are left out.
   */
  public static double logDensity(Pose2D from, Pose2D motion, Pose2D sigma, Pose2D to) {
    Pose2D moved = to.ominus(from);
    return logGaussian(moved.x() - motion.x(), sigma.x())
        + logGaussian(moved.y() - motion.y(), sigma.y())
        + logGaussian(Pose2D.normalizeAngle(moved.theta() - motion.theta()), sigma.theta());
  }

  private static double logGaussian(double e, double sigma) {
    return sigma == 0 ? 0 : -0.5 * (e / sigma) * (e / sigma);
  }
}
