package org.stormslam.core.testing;

import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;

/** Hand-made lasers, readings and a box-room world for the filter tests. */
public final class Scans {

  private Scans() {}

  /** A laser at the robot's origin, ranges [0, 50). */
  public static LaserParams laser(int beams, double angleMin, double increment) {
    return new LaserParams(beams, angleMin, increment, 0, 50, Pose2D.ZERO);
  }

  public static LaserReading reading(double stamp, Pose2D odometry, LaserParams laser,
      float... ranges) {
    return new LaserReading(stamp, odometry, laser, ranges);
  }

  /** A one-beam reading, for tests that only care about the odometry and the stamp. */
  public static LaserReading odometryOnly(double stamp, Pose2D odometry) {
    return reading(stamp, odometry, laser(1, 0, 1), 1f);
  }

  /** The defaults with a few parameters changed: pairs of (Parameter, value). */
  public static SlamConfig config(Object... pairs) {
    SlamConfig c = SlamConfig.defaults();
    for (int k = 0; k < pairs.length; k += 2) {
      c = c.with((Parameter) pairs[k], ((Number) pairs[k + 1]).doubleValue());
    }
    return c;
  }

  /**
   * Ranges a laser at robot pose {@code robot} measures in the axis-aligned room
   * [x0, x1] × [y0, y1] (the laser must be inside it).
   */
  public static float[] boxRoom(LaserParams laser, Pose2D robot, double x0, double y0,
      double x1, double y1) {
    Pose2D sensor = robot.oplus(laser.mounting());
    float[] ranges = new float[laser.beamCount()];
    for (int i = 0; i < ranges.length; i++) {
      double a = sensor.theta() + laser.beamAngle(i);
      double dx = Math.cos(a);
      double dy = Math.sin(a);
      double t = Double.POSITIVE_INFINITY;
      if (dx > 1e-12) {
        t = Math.min(t, (x1 - sensor.x()) / dx);
      } else if (dx < -1e-12) {
        t = Math.min(t, (x0 - sensor.x()) / dx);
      }
      if (dy > 1e-12) {
        t = Math.min(t, (y1 - sensor.y()) / dy);
      } else if (dy < -1e-12) {
        t = Math.min(t, (y0 - sensor.y()) / dy);
      }
      ranges[i] = (float) t;
    }
    return ranges;
  }
}
