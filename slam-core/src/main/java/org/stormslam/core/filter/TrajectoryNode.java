package org.stormslam.core.filter;

import org.stormslam.core.geometry.Pose2D;

/**
 * A node of the trajectory tree: a particle's pose at one processed reading and a link to the
 * node of its ancestor at the previous processed reading. Particles that descend from a common
 * ancestor share the nodes up to it, so resampling never copies trajectories. Immutable.
 */
public record TrajectoryNode(TrajectoryNode parent, int readingIndex, double stamp, Pose2D pose) {

  /** Number of nodes from here to the root, this one included. */
  public int depth() {
    int d = 0;
    for (TrajectoryNode n = this; n != null; n = n.parent) {
      d++;
    }
    return d;
  }
}
