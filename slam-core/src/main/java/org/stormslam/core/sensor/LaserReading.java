package org.stormslam.core.sensor;

import org.stormslam.core.geometry.Pose2D;

/**
 * One laser scan paired with the odometry pose of the robot at the scan's time.
 *
 * <p>Ranges are float32, as on the wire, so that every path into the filter (file reader, wire
 * decoder) sees the same bits. {@code ranges.length == laser.beamCount()} always. The array is
 * owned by the reading and must not be modified after construction.
 *
 * @param stamp seconds (any epoch; used for temporalUpdate and the output trajectory)
 */
public record LaserReading(double stamp, Pose2D odometry, LaserParams laser, float[] ranges) {

  public LaserReading {
    if (!Double.isFinite(stamp)) {
      throw new IllegalArgumentException("stamp is not finite: " + stamp);
    }
    if (odometry == null || !odometry.isFinite()) {
      throw new IllegalArgumentException("odometry is not finite: " + odometry);
    }
    if (ranges.length != laser.beamCount()) {
      throw new IllegalArgumentException(
          "scan has " + ranges.length + " ranges, laser declares " + laser.beamCount());
    }
  }
}
