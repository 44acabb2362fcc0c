package org.stormslam.core.filter;

import java.util.Locale;
import java.util.Optional;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserReading;

/**
 * The limit on a map's extent ({@code maxMapExtent}): a reading is taken only while its odometry
 * lies in the square of that side centred on the initial extent. Every particle's map window
 * grows to include the initial extent and what the particle saw, so this bounds each map's
 * memory; without it one reading with a wild odometry (a teleport of 10⁷ m) grew every window
 * past what an array can index and stopped the run. GMapping has no such limit.
 */
public final class MapExtent {

  private MapExtent() {}

  /** Why {@code reading} is refused under {@code config}, or empty when it may be taken. */
  public static Optional<String> refusal(SlamConfig config, LaserReading reading) {
    Pose2D odometry = reading.odometry();
    double half = config.maxMapExtent() / 2;
    double cx = (config.xmin() + config.xmax()) / 2;
    double cy = (config.ymin() + config.ymax()) / 2;
    if (Math.abs(odometry.x() - cx) <= half && Math.abs(odometry.y() - cy) <= half) {
      return Optional.empty();
    }
    return Optional.of(String.format(Locale.ROOT,
        "odometry (%.6g, %.6g) lies outside the map's extent (maxMapExtent %.6g m: x in [%.6g,"
            + " %.6g], y in [%.6g, %.6g])",
        odometry.x(), odometry.y(), config.maxMapExtent(), cx - half, cx + half, cy - half,
        cy + half));
  }
}
