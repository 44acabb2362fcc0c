package org.stormslam.core.input;

import java.io.IOException;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.Collections;
import java.util.List;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;

/**
 * Reads a TUM trajectory ({@code stamp x y z qx qy qz qw} per line; {@code #} comments and
 * blank lines skipped) as 2-D poses: x, y, and the yaw of the quaternion (z and any roll or
 * pitch are dropped). Any TUM file works, not only {@link TrajectoryWriter}'s.
 */
public final class TrajectoryReader {

  private static final int FIELDS = 8;

  private TrajectoryReader() {}

  public static List<StampedPose> readTum(Path file) throws IOException {
    List<StampedPose> poses = new ArrayList<>();
    try (LineInput in = LineInput.open(file)) {
      for (String line = in.nextLine(); line != null; line = in.nextLine()) {
        String[] f = LineInput.splitOnBlanks(line);
        if (f.length == 0 || f[0].startsWith("#")) {
          continue;
        }
        in.expectFieldCount(f, FIELDS, "TUM pose");
        double[] v = new double[FIELDS];
        for (int i = 0; i < FIELDS; i++) {
          v[i] = in.parseDouble(f[i], "field " + (i + 1));
          if (!Double.isFinite(v[i])) {
            throw in.error("field " + (i + 1) + " is not finite: " + f[i]);
          }
        }
        poses.add(new StampedPose(v[0], new Pose2D(v[1], v[2], yaw(v[4], v[5], v[6], v[7]))));
      }
    }
    return Collections.unmodifiableList(poses);
  }

  /** Rotation about z of the unit quaternion (qx, qy, qz, qw), in [-π, π). */
  static double yaw(double qx, double qy, double qz, double qw) {
    return Pose2D.normalizeAngle(
        Math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz)));
  }
}
