package org.stormslam.topology.step;

import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import java.util.ArrayList;
import java.util.Collections;
import java.util.IdentityHashMap;
import java.util.List;
import java.util.Map;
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

  /**
   * The tree as a checkpoint holds it: every node reachable from a current particle once,
   * parents before children, then each particle's node.
   */
  void write(Output out) {
    Map<TrajectoryNode, Integer> ids = new IdentityHashMap<>();
    List<TrajectoryNode> order = new ArrayList<>();
    for (TrajectoryNode leaf : nodes == null ? new TrajectoryNode[0] : nodes) {
      List<TrajectoryNode> up = new ArrayList<>();
      for (TrajectoryNode n = leaf; n != null && !ids.containsKey(n); n = n.parent()) {
        up.add(n);
      }
      for (int k = up.size() - 1; k >= 0; k--) {
        ids.put(up.get(k), order.size());
        order.add(up.get(k));
      }
    }
    out.writeVarInt(order.size(), true);
    for (TrajectoryNode n : order) {
      out.writeVarInt(n.parent() == null ? 0 : ids.get(n.parent()) + 1, true);
      out.writeVarInt(n.readingIndex(), true);
      out.writeDouble(n.stamp());
      out.writeDouble(n.pose().x());
      out.writeDouble(n.pose().y());
      out.writeDouble(n.pose().theta());
    }
    out.writeVarInt(nodes == null ? -1 : nodes.length, false);
    for (TrajectoryNode leaf : nodes == null ? new TrajectoryNode[0] : nodes) {
      out.writeVarInt(leaf == null ? 0 : ids.get(leaf) + 1, true);
    }
  }

  /** The tree {@link #write} wrote; the next best path goes whole to the map builder. */
  static TrajectoryTree read(Input in) {
    int m = in.readVarInt(true);
    TrajectoryNode[] table = new TrajectoryNode[m];
    for (int k = 0; k < m; k++) {
      int parent = in.readVarInt(true);
      int readingIndex = in.readVarInt(true);
      double stamp = in.readDouble();
      Pose2D pose = new Pose2D(in.readDouble(), in.readDouble(), in.readDouble());
      table[k] = new TrajectoryNode(parent == 0 ? null : table[parent - 1], readingIndex, stamp,
          pose);
    }
    TrajectoryTree tree = new TrajectoryTree();
    int n = in.readVarInt(false);
    if (n >= 0) {
      tree.nodes = new TrajectoryNode[n];
      for (int i = 0; i < n; i++) {
        int id = in.readVarInt(true);
        tree.nodes[i] = id == 0 ? null : table[id - 1];
      }
    }
    return tree;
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
