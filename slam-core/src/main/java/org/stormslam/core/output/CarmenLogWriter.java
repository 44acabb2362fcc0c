package org.stormslam.core.output;

import java.io.BufferedWriter;
import java.io.IOException;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.List;
import java.util.Locale;
import java.util.Optional;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.input.CarmenLogReader;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;

/**
 * Writes the "corrected log" of a run: a CARMEN log whose FLASER lines carry the SLAM pose as
 * {@code x y θ} and the reading's own odometry as {@code odom_x odom_y odom_θ}, the form the
 * CARMEN and Freiburg tools expect. {@link CarmenLogReader} reads it back to the same readings.
 *
 * <p>The log starts with {@code PARAM robot_front_laser_max} and
 * {@code PARAM robot_frontlaser_offset}, so that the range limit and mounting survive the round
 * trip. FLASER implies the beam angles from the beam count, so only lasers with that geometry
 * and a mounting straight ahead, (d, 0, 0), can be written; FLASER has no range minimum, so the
 * laser's rangeMin is not kept. Numbers are written as the shortest plain decimal that parses
 * back to the same float32 (ranges) or double (poses, stamps).
 */
public final class CarmenLogWriter {

  private static final double ANGLE_TOLERANCE = 1e-9;

  private CarmenLogWriter() {}

  /**
   * One FLASER line per corrected pose, paired with the reading that has the same stamp.
   *
   * @param readings the run's input, in time order
   * @param corrected the SLAM trajectory, in time order; usually only the processed readings
   * @throws IllegalArgumentException when a pose has no reading of its stamp, or the readings'
   *     lasers cannot be written as FLASER or differ from each other
   */
  public static void writeCorrected(
      List<LaserReading> readings, List<StampedPose> corrected, Path file) throws IOException {
    Optional<String> notFlaser = whyNotFlaser(readings);
    if (notFlaser.isPresent()) {
      throw new IllegalArgumentException(notFlaser.get());
    }
    LaserParams laser = readings.get(0).laser();
    try (BufferedWriter out = Files.newBufferedWriter(file, StandardCharsets.UTF_8)) {
      out.write("# stormslam corrected log: FLASER x y theta = SLAM pose, "
          + "odom_x odom_y odom_theta = odometry\n");
      out.write("PARAM robot_front_laser_max " + Decimal.plain(laser.rangeMax()) + " nohost 0\n");
      out.write("PARAM robot_frontlaser_offset " + Decimal.plain(laser.mounting().x())
          + " nohost 0\n");
      int next = 0;
      for (StampedPose pose : corrected) {
        while (next < readings.size() && readings.get(next).stamp() != pose.stamp()) {
          next++;
        }
        if (next == readings.size()) {
          throw new IllegalArgumentException("corrected pose at stamp " + pose.stamp()
              + " has no reading of that stamp (both lists must be in time order)");
        }
        out.write(flaserLine(readings.get(next), pose.pose()));
        out.write('\n');
        next++;
      }
    }
  }

  /**
   * Why these readings cannot be written as FLASER lines, or empty when they can: FLASER implies
   * the beam angles from the beam count, a laser mounted straight ahead, and one laser per log.
   */
  public static Optional<String> whyNotFlaser(List<LaserReading> readings) {
    if (readings.isEmpty()) {
      return Optional.of("no readings to write");
    }
    LaserParams first = readings.get(0).laser();
    for (LaserReading r : readings) {
      String reason = whyNotFlaser(r.laser(), first);
      if (reason != null) {
        return Optional.of("reading at " + r.stamp() + ": " + reason);
      }
    }
    return Optional.empty();
  }

  private static String whyNotFlaser(LaserParams laser, LaserParams first) {
    LaserParams implied =
        CarmenLogReader.flaserGeometry(laser.beamCount(), laser.rangeMax(), laser.mounting());
    if (Math.abs(laser.angleMin() - implied.angleMin()) > ANGLE_TOLERANCE
        || Math.abs(laser.angleIncrement() - implied.angleIncrement()) > ANGLE_TOLERANCE) {
      // in degrees and beams: the usual mismatch is Simbad's beams on the edges of their
      // sectors, half a beam from where a reader would put them
      return String.format(Locale.ROOT,
          "a FLASER line has no beam angles, and a reader would spread %d beams from %.3f° every"
              + " %.4f°, but this laser's beams start at %.3f° every %.4f° (its first beam"
              + " %+.2f beams off)",
          laser.beamCount(), Math.toDegrees(implied.angleMin()),
          Math.toDegrees(implied.angleIncrement()), Math.toDegrees(laser.angleMin()),
          Math.toDegrees(laser.angleIncrement()),
          (laser.angleMin() - implied.angleMin()) / laser.angleIncrement());
    }
    if (laser.mounting().y() != 0 || laser.mounting().theta() != 0) {
      return "FLASER can only express a laser mounted straight ahead, (d, 0, 0), not "
          + laser.mounting();
    }
    if (laser.rangeMax() != first.rangeMax() || !laser.mounting().equals(first.mounting())) {
      return "a CARMEN log has one range limit and mounting; this reading's differ from the "
          + "first reading's";
    }
    return null;
  }

  static String flaserLine(LaserReading r, Pose2D pose) {
    StringBuilder b = new StringBuilder(16 + 8 * r.ranges().length);
    b.append("FLASER ").append(r.ranges().length);
    for (float range : r.ranges()) {
      b.append(' ').append(Decimal.plain(range));
    }
    appendPose(b, pose);
    appendPose(b, r.odometry());
    String stamp = Decimal.plain(r.stamp());
    return b.append(' ').append(stamp).append(" nohost ").append(stamp).toString();
  }

  private static void appendPose(StringBuilder b, Pose2D p) {
    b.append(' ').append(Decimal.plain(p.x()))
        .append(' ').append(Decimal.plain(p.y()))
        .append(' ').append(Decimal.plain(p.theta()));
  }
}
