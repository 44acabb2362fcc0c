package org.stormslam.topology.step;

import java.util.ArrayList;
import java.util.Collections;
import java.util.List;
import org.stormslam.core.filter.ParticleValue;
import org.stormslam.core.filter.TrajectoryNode;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.topology.messages.BestPathMessage;

/**
 * The resampler's copy of the whole trajectory tree. Tasks report only the newest node of each
 * particle; a node is identified by (step, particle index), and its parent is the node of the
 * particle's parent in the previous generation — which the resampler drew itself.
 */
final class TrajectoryTree {

  /** The full node of every current particle (null before step 0). */
  private TrajectoryNode[] nodes;
  /** The best path last sent to the map builder, root first. */
  private List<TrajectoryNode> sentPath = new ArrayList<>();

  /** Links this step's reported heads to their particles' nodes; null values are lost ones. */
  void extend(ParticleValue[] values) {
    TrajectoryNode[] next = new TrajectoryNode[values.length];
    for (int i = 0; i < values.length; i++) {
      if (values[i] != null) {
        TrajectoryNode head = values[i].node();
        next[i] = new TrajectoryNode(nodes == null ? null : nodes[i], head.readingIndex(),
            head.stamp(), head.pose());
      }
    }
    nodes = next;
  }

  /** The new generation descends from {@code parents}. */
  void resampled(int[] parents) {
    TrajectoryNode[] next = new TrajectoryNode[parents.length];
    for (int j = 0; j < parents.length; j++) {
      next[j] = nodes[parents[j]];
    }
    nodes = next;
  }

  /** The path to particle {@code leaf} as a change of the one sent last: the common prefix is kept. */
  BestPathMessage pathChange(String session, long step, int leaf) {
    List<TrajectoryNode> path = new ArrayList<>();
    for (TrajectoryNode node = nodes[leaf]; node != null; node = node.parent()) {
      path.add(node);
    }
    Collections.reverse(path);
    int keep = 0;
    while (keep < sentPath.size() && keep < path.size() && sentPath.get(keep) == path.get(keep)) {
      keep++;
    }
    int m = path.size() - keep;
    int[] indices = new int[m];
    double[] stamps = new double[m];
    Pose2D[] poses = new Pose2D[m];
    for (int k = 0; k < m; k++) {
      TrajectoryNode node = path.get(keep + k);
      indices[k] = node.readingIndex();
      stamps[k] = node.stamp();
      poses[k] = node.pose();
    }
    sentPath = path;
    return new BestPathMessage(session, step, keep, indices, stamps, poses);
  }
}
