package org.stormslam.topology.messages;

import java.util.Objects;
import org.stormslam.core.geometry.Pose2D;

/**
 * Resampler → MapBuildingBolt after step {@code step}: the best particle's path through the
 * trajectory tree, as a change of the previous one: keep its first {@code keep} nodes, then
 * append these (reading index, stamp, pose) nodes, oldest first. Paths of consecutive steps
 * share all but a short tail, so this stays small.
 */
public record BestPathMessage(
    String session, long step, int keep, int[] readingIndices, double[] stamps, Pose2D[] poses) implements SessionMessage {

  public BestPathMessage {
    MessageChecks.session(session);
    MessageChecks.step(step);
    MessageChecks.nonNegative(keep, "kept path length");
    if (readingIndices.length != stamps.length || stamps.length != poses.length) {
      throw new IllegalArgumentException("path of " + readingIndices.length + " indices, "
          + stamps.length + " stamps, " + poses.length + " poses");
    }
    for (int k = 0; k < poses.length; k++) {
      MessageChecks.nonNegative(readingIndices[k], "reading index");
      Objects.requireNonNull(poses[k], "pose");
    }
    readingIndices = readingIndices.clone();
    stamps = stamps.clone();
    poses = poses.clone();
  }

  @Override
  public int[] readingIndices() {
    return readingIndices.clone();
  }

  @Override
  public double[] stamps() {
    return stamps.clone();
  }

  @Override
  public Pose2D[] poses() {
    return poses.clone();
  }
}
