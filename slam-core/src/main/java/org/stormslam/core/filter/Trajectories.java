package org.stormslam.core.filter;

import java.util.ArrayList;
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

  private Trajectories() {}

  /**
   * @param odometry the stamp and odometry of every reading, in input order
   * @param leaf the particle's newest node
   * @param calibrateScale whether the dead reckoning between processed readings scales the
   *     odometry's translation by {@link #odometryScale}
   * @return one pose per reading: the node's pose at processed readings; at a reading k after
   *     processed reading p, {@code pose_p ⊕ (odom_k ⊖ odom_p)}, its translation scaled
   */
  public static List<StampedPose> assemble(
      List<StampedPose> odometry, TrajectoryNode leaf, boolean calibrateScale) {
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
        Pose2D d = odom.ominus(anchorOdometry);
        pose = anchor.oplus(new Pose2D(scale * d.x(), scale * d.y(), d.theta()));
      } else {
        pose = odom;
      }
      out.add(new StampedPose(odometry.get(k).stamp(), pose));
    }
    return out;
  }

  /**
   * How much farther the path travelled between its processed readings than the odometry said:
   * the sum of the matched translations over the sum of the odometry's (the lengths only, so a
   * reversal the odometry reported forwards counts as travel too). 1 until the odometry has
   * travelled {@link #MIN_CALIBRATION_TRAVEL}. The matcher corrects a wrong scale at every
   * processed reading, but the readings between them are dead-reckoned, and with odometry 5%
   * long that is up to 5 cm per metre: on Intel it raised the error by a quarter.
   */
  static double odometryScale(List<StampedPose> odometry, TrajectoryNode leaf) {
    double matched = 0;
    double reported = 0;
    for (TrajectoryNode node = leaf; node != null && node.parent() != null; node = node.parent()) {
      TrajectoryNode before = node.parent();
      Pose2D m = node.pose().ominus(before.pose());
      Pose2D o = odometry.get(node.readingIndex()).pose()
          .ominus(odometry.get(before.readingIndex()).pose());
      matched += Math.hypot(m.x(), m.y());
      reported += Math.hypot(o.x(), o.y());
    }
    return reported >= MIN_CALIBRATION_TRAVEL ? matched / reported : 1;
  }
}
