package org.stormslam.core.output;

import java.io.BufferedWriter;
import java.io.IOException;
import java.math.BigDecimal;
import java.math.RoundingMode;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.List;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;

/**
 * Writes a trajectory in the TUM RGB-D format that evo and the TUM tools read: one line per
 * pose, {@code stamp x y z qx qy qz qw}, single-space separated, z = 0 and the yaw as a rotation
 * about z. Stamps have 6 decimals (µs), the other values 10, so that x, y and yaw read back
 * within 1e-9.
 *
 * <p>Each value is its exact binary value correctly rounded (ties to even), as C's printf and the
 * gateway's Python writer round: Java's {@code %.10f} rounds the shortest decimal that reads
 * back as the value instead, half up, and so wrote -20.8493332030 for the double nearest
 * -20.84933320295 (exactly -20.849333202949999588…), where the gateway wrote …029 for the same
 * pose of a local run.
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
    return fixed(sp.stamp(), 6) + " " + fixed(p.x() + 0.0, 10) + " " + fixed(p.y() + 0.0, 10)
        + " 0 0 0 " + fixed(Math.sin(half) + 0.0, 10) + " " + fixed(Math.cos(half), 10);
  }

  /**
   * {@code v} (finite) with {@code decimals} decimals, its exact value rounded half to even; a
   * negative value that rounds to zero keeps its sign, as printf's {@code %.*f}.
   */
  static String fixed(double v, int decimals) {
    BigDecimal d = new BigDecimal(v).setScale(decimals, RoundingMode.HALF_EVEN);
    String s = d.toPlainString();
    return v < 0 && d.signum() == 0 ? "-" + s : s;
  }
}
