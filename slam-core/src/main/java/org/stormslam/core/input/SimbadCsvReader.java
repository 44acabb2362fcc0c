package org.stormslam.core.input;

import java.io.IOException;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.Collections;
import java.util.List;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;

/**
 * Reads the CSV logs of the Simbad simulator runs: one reading per line,
 * {@code range_max, range_min, angle_min, angle_max, angle_increment, x, y, θ, r1, .., rn}
 * (comma-separated, blanks around a field allowed). {@code docs/input-formats.md} states the
 * same rules for the Python gateway.
 *
 * <ul>
 *   <li>The format has no time column: the stamp of a reading is its 0-based index (seconds),
 *       counting readings only (blank lines are skipped and not counted).
 *   <li>Odometry = (x, y, θ); the laser sits at the robot's origin (zero mounting).
 *   <li>n must equal round((angle_max − angle_min) / angle_increment) or one more (scans that
 *       include both ends), and lie in [1, {@link LaserParams#MAX_BEAMS}].
 *   <li>Ranges are parsed straight to float32 and kept as written.
 * </ul>
 */
public final class SimbadCsvReader {

  private static final int HEADER_FIELDS = 8;

  private SimbadCsvReader() {}

  public static List<LaserReading> read(Path file) throws IOException {
    List<LaserReading> readings = new ArrayList<>();
    try (LineInput in = LineInput.open(file)) {
      for (String line = in.nextLine(); line != null; line = in.nextLine()) {
        if (!line.isBlank()) {
          readings.add(reading(in, line.split(",", -1), readings.size()));
        }
      }
    }
    return Collections.unmodifiableList(readings);
  }

  private static LaserReading reading(LineInput in, String[] f, int index)
      throws LogFormatException {
    if (f.length <= HEADER_FIELDS) {
      throw in.error("expected " + HEADER_FIELDS + " header fields and at least one range, found "
          + f.length + " fields");
    }
    double rangeMax = in.parseDouble(f[0].strip(), "range_max");
    double rangeMin = in.parseDouble(f[1].strip(), "range_min");
    double angleMin = in.parseDouble(f[2].strip(), "angle_min");
    double angleMax = in.parseDouble(f[3].strip(), "angle_max");
    double increment = in.parseDouble(f[4].strip(), "angle_increment");
    Pose2D odometry = new Pose2D(in.parseDouble(f[5].strip(), "x"),
        in.parseDouble(f[6].strip(), "y"), in.parseDouble(f[7].strip(), "θ"));
    int n = f.length - HEADER_FIELDS;
    if (n > LaserParams.MAX_BEAMS) {
      throw in.error("beam count " + n + " outside [1, " + LaserParams.MAX_BEAMS + "]");
    }
    long implied = Math.round((angleMax - angleMin) / increment);
    if (n != implied && n != implied + 1) {
      throw in.error(n + " ranges, but the angles imply " + implied + " or " + (implied + 1)
          + " beams");
    }
    float[] ranges = new float[n];
    for (int i = 0; i < n; i++) {
      ranges[i] = in.parseFloat(f[HEADER_FIELDS + i].strip(), "range " + i);
    }
    try {
      LaserParams laser = new LaserParams(n, angleMin, increment, rangeMin, rangeMax, Pose2D.ZERO);
      return new LaserReading(index, odometry, laser, ranges);
    } catch (IllegalArgumentException e) {
      throw in.error(e.getMessage());
    }
  }
}
