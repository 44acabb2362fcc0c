package org.stormslam.core.geometry;

/**
 * A rigid 2-D pose (x, y in metres, theta in radians), immutable.
 *
 * <p>{@link #oplus} is the pose compounding operator of the SLAM literature; {@link #ominus} its
 * inverse ("this expressed in the frame of {@code base}").
 */
public record Pose2D(double x, double y, double theta) {

  public static final Pose2D ZERO = new Pose2D(0, 0, 0);

  /** Wraps an angle into [-pi, pi). */
  public static double normalizeAngle(double a) {
    if (a >= -Math.PI && a < Math.PI) {
      return a;
    }
    double w = a - 2 * Math.PI * Math.floor((a + Math.PI) / (2 * Math.PI));
    return w >= Math.PI ? w - 2 * Math.PI : w;
  }

  /** this ⊕ d: the motion {@code d}, given in this pose's frame, applied to this pose. */
  public Pose2D oplus(Pose2D d) {
    double c = Math.cos(theta);
    double s = Math.sin(theta);
    return new Pose2D(
        x + c * d.x - s * d.y, y + s * d.x + c * d.y, normalizeAngle(theta + d.theta));
  }

  /** this ⊖ base: this pose expressed in the frame of {@code base} (so base ⊕ result = this). */
  public Pose2D ominus(Pose2D base) {
    double c = Math.cos(base.theta);
    double s = Math.sin(base.theta);
    double dx = x - base.x;
    double dy = y - base.y;
    return new Pose2D(c * dx + s * dy, -s * dx + c * dy, normalizeAngle(theta - base.theta));
  }

  /** The inverse transform: ZERO ⊖ this. */
  public Pose2D inverse() {
    return ZERO.ominus(this);
  }

  public boolean isFinite() {
    return Double.isFinite(x) && Double.isFinite(y) && Double.isFinite(theta);
  }
}
