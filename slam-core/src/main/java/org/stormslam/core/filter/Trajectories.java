package org.stormslam.core.filter;

import java.util.ArrayList;
import java.util.Arrays;
import java.util.List;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;

/** Turns a particle's trajectory tree path into a pose for every input reading. */
public final class Trajectories {

  /**
   * Odometry travel (m) between the path's processed readings below which its scale is not
   * estimated: over the first metres a centimetre of matching noise is a percent of scale.
   */
  static final double MIN_CALIBRATION_TRAVEL = 5.0;

  /** Reported travel (m) below which an increment's scale is mostly matching noise. */
  static final double MIN_INCREMENT = 0.25;

  /**
   * blendDeadReckoning: metres of travel a radian of turn counts as when a stretch's mismatch is
   * spread along it (a turn in place moves the pose too).
   */
  static final double TURN_AS_TRAVEL = 0.3;

  private Trajectories() {}

  /**
   * @param odometry the stamp and odometry of every reading, in input order
   * @param leaf the particle's newest node
   * @param calibrateScale whether the dead reckoning between processed readings scales the
   *     odometry's translation by {@link #odometryScale}
   * @param blend whether the dead reckoning between two processed readings ends at the second:
   *     see {@link #spreadMismatch}
   * @return one pose per reading: the node's pose at processed readings; at a reading k after
   *     processed reading p, {@code pose_p ⊕ (odom_k ⊖ odom_p)}, its translation scaled when a
   *     processed reading follows (the readings after the leaf's keep the odometry as reported:
   *     no match has checked the path there yet, and it is the pose answered for them online,
   *     which the gateway writes for a reading that a trajectory reply does not cover)
   */
  public static List<StampedPose> assemble(
      List<StampedPose> odometry, TrajectoryNode leaf, boolean calibrateScale, boolean blend) {
    Pose2D[] corrected = new Pose2D[odometry.size()];
    for (TrajectoryNode node = leaf; node != null; node = node.parent()) {
      corrected[node.readingIndex()] = node.pose();
    }
    double scale = calibrateScale ? odometryScale(odometry, leaf) : 1;
    List<StampedPose> out = new ArrayList<>(odometry.size());
    Pose2D anchor = null;
    Pose2D anchorOdometry = null;
    for (int k = 0; k < corrected.length; k++) {
      Pose2D odom = odometry.get(k).pose();
      Pose2D pose;
      if (corrected[k] != null) {
        pose = corrected[k];
        anchor = pose;
        anchorOdometry = odom;
      } else if (anchor != null) {
        pose = reckoned(anchor, odom.ominus(anchorOdometry), k > leaf.readingIndex() ? 1 : scale);
      } else {
        pose = odom;
      }
      out.add(new StampedPose(odometry.get(k).stamp(), pose));
    }
    if (blend) {
      spreadMismatch(out, odometry, corrected, scale);
    }
    return out;
  }

  /** {@code anchor ⊕ d}, the translation of the odometry increment {@code d} scaled. */
  private static Pose2D reckoned(Pose2D anchor, Pose2D d, double scale) {
    return anchor.oplus(new Pose2D(scale * d.x(), scale * d.y(), d.theta()));
  }

  /**
   * Dead reckoning from a processed reading p does not arrive at the next one, q: the odometry
   * drifted, or lies (100 ms ahead, 5% long), and the match at q says by how much. Each reading
   * in between moves by that mismatch (x, y, θ in the map frame) times how far along the stretch
   * it lies — by the odometry's travel, a radian of turn counting {@value #TURN_AS_TRAVEL} m; by
   * reading count where it reports none — so the path runs from match to match. The readings
   * after the last processed one have no q and keep the dead reckoning.
   */
  private static void spreadMismatch(List<StampedPose> out, List<StampedPose> odometry,
      Pose2D[] corrected, double scale) {
    int p = -1;
    for (int q = 0; q < corrected.length; q++) {
      if (corrected[q] == null) {
        continue;
      }
      if (p >= 0 && q > p + 1) {
        Pose2D reckoned =
            reckoned(corrected[p], odometry.get(q).pose().ominus(odometry.get(p).pose()), scale);
        double ex = corrected[q].x() - reckoned.x();
        double ey = corrected[q].y() - reckoned.y();
        double et = Pose2D.normalizeAngle(corrected[q].theta() - reckoned.theta());
        double[] along = new double[q - p + 1];
        for (int k = p + 1; k <= q; k++) {
          Pose2D a = odometry.get(k - 1).pose();
          Pose2D b = odometry.get(k).pose();
          along[k - p] = along[k - p - 1] + Math.hypot(b.x() - a.x(), b.y() - a.y())
              + TURN_AS_TRAVEL * Math.abs(Pose2D.normalizeAngle(b.theta() - a.theta()));
        }
        double total = along[q - p];
        for (int k = p + 1; k < q; k++) {
          double f = total > 1e-9 ? along[k - p] / total : (double) (k - p) / (q - p);
          Pose2D o = out.get(k).pose();
          out.set(k, new StampedPose(out.get(k).stamp(), new Pose2D(o.x() + f * ex,
              o.y() + f * ey, Pose2D.normalizeAngle(o.theta() + f * et))));
        }
      }
      p = q;
    }
  }

  /**
   * How much farther the path travelled between its processed readings than the odometry said:
   * the median, over the increments between processed readings where the odometry reported at
   * least {@link #MIN_INCREMENT} of travel, of the matched length over the reported one (lengths,
   * so a reversal reported forwards counts as travel too); 1 until those increments add up to
   * {@link #MIN_CALIBRATION_TRAVEL}. The median, not the ratio of the sums: an increment whose
   * odometry froze for part of it (a dropout) is not a scale error, and with 2 s dropouts once a
   * minute the sums put the scale of clean odometry at 1.03. The matcher corrects a wrong scale
   * at every processed reading, but the readings between them are dead-reckoned, and with
   * odometry 5% long that is up to 5 cm per metre: on Intel it raised the error by a quarter.
   */
  static double odometryScale(List<StampedPose> odometry, TrajectoryNode leaf) {
    if (leaf == null) {
      return 1;
    }
    double[] ratios = new double[leaf.depth()];
    int n = 0;
    double reported = 0;
    for (TrajectoryNode node = leaf; node.parent() != null; node = node.parent()) {
      TrajectoryNode before = node.parent();
      Pose2D m = node.pose().ominus(before.pose());
      Pose2D o = odometry.get(node.readingIndex()).pose()
          .ominus(odometry.get(before.readingIndex()).pose());
      double length = Math.hypot(o.x(), o.y());
      if (length >= MIN_INCREMENT) {
        ratios[n++] = Math.hypot(m.x(), m.y()) / length;
        reported += length;
      }
    }
    if (reported < MIN_CALIBRATION_TRAVEL) {
      return 1;
    }
    Arrays.sort(ratios, 0, n);
    return n % 2 == 1 ? ratios[n / 2] : (ratios[n / 2 - 1] + ratios[n / 2]) / 2;
  }
}
