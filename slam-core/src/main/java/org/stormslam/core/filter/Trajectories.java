package org.stormslam.core.filter;

import java.util.ArrayList;
import java.util.List;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;

/** Turns a particle's trajectory tree path into a pose for every input reading. */
public final class Trajectories {

  private Trajectories() {}

  /**
   * @param odometry the stamp and odometry of every reading, in input order
   * @param leaf the particle's newest node
   * @return one pose per reading: the node's pose at processed readings; at a reading k after
   *     processed reading p, {@code pose_p ⊕ (odom_k ⊖ odom_p)}
   */
  public static List<StampedPose> assemble(List<StampedPose> odometry, TrajectoryNode leaf) {
    Pose2D[] corrected = new Pose2D[odometry.size()];
    for (TrajectoryNode node = leaf; node != null; node = node.parent()) {
      corrected[node.readingIndex()] = node.pose();
    }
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
        pose = anchor.oplus(odom.ominus(anchorOdometry));
      } else {
        pose = odom;
      }
      out.add(new StampedPose(odometry.get(k).stamp(), pose));
    }
    return out;
  }
}
