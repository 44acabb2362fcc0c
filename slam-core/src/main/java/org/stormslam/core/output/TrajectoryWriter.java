package org.stormslam.core.output;

import java.io.BufferedWriter;
import java.io.IOException;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.List;
import java.util.Locale;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;

/**
 * Writes a trajectory in the TUM RGB-D format that evo and the TUM tools read: one line per
 * pose, {@code stamp x y z qx qy qz qw}, single-space separated, z = 0 and the yaw as a rotation
 * about z. Stamps have 6 decimals (µs), the other values 10, so that x, y and yaw read back
 * within 1e-9.
 */
public final class TrajectoryWriter {

  private TrajectoryWriter() {}

  public static void writeTum(List<StampedPose> trajectory, Path file) throws IOException {
    try (BufferedWriter out = Files.newBufferedWriter(file, StandardCharsets.UTF_8)) {
      for (StampedPose sp : trajectory) {
        out.write(tumLine(sp));
        out.write('\n');
      }
    }
  }

  static String tumLine(StampedPose sp) {
    Pose2D p = sp.pose();
    double half = p.theta() / 2;
    return String.format(Locale.ROOT, "%.6f %.10f %.10f 0 0 0 %.10f %.10f",
        sp.stamp(), p.x() + 0.0, p.y() + 0.0, Math.sin(half) + 0.0, Math.cos(half));
  }
}
