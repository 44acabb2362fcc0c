package org.stormslam.topology.assign;

import java.util.Arrays;

/**
 * Where the particles should live after a resampling. The N new particles descend from old
 * particles ({@code parentOf[j]} is the old index of new particle j); old particle k lives on
 * task {@code parentTask[k]} with map {@code parentMaps[k]}; task t already holds the patches
 * {@code patchesHeld[t]} (any order, duplicates allowed).
 */
public final class ReassignmentProblem {

  private final int taskCount;
  private final int[] parentOf;
  private final int[] parentTask;
  private final MapFootprint[] parentMaps;
  private final long[][] heldSorted;

  public ReassignmentProblem(
      int taskCount, int[] parentOf, int[] parentTask, MapFootprint[] parentMaps,
      long[][] patchesHeld) {
    if (taskCount < 1) {
      throw new IllegalArgumentException("need at least one task, got " + taskCount);
    }
    if (parentTask.length != parentMaps.length) {
      throw new IllegalArgumentException(
          parentTask.length + " parent tasks but " + parentMaps.length + " parent maps");
    }
    if (patchesHeld.length != taskCount) {
      throw new IllegalArgumentException(
          patchesHeld.length + " held-patch sets for " + taskCount + " tasks");
    }
    for (int t : parentTask) {
      if (t < 0 || t >= taskCount) {
        throw new IllegalArgumentException("parent task " + t + " outside [0, " + taskCount + ")");
      }
    }
    for (int k : parentOf) {
      if (k < 0 || k >= parentTask.length) {
        throw new IllegalArgumentException(
            "parent " + k + " outside [0, " + parentTask.length + ")");
      }
    }
    this.taskCount = taskCount;
    this.parentOf = parentOf.clone();
    this.parentTask = parentTask.clone();
    this.parentMaps = parentMaps.clone();
    this.heldSorted = new long[taskCount][];
    for (int t = 0; t < taskCount; t++) {
      heldSorted[t] = patchesHeld[t].clone();
      Arrays.sort(heldSorted[t]);
    }
  }

  public int taskCount() {
    return taskCount;
  }

  public int particleCount() {
    return parentOf.length;
  }

  /** The task that holds new particle j's parent. */
  public int homeTask(int j) {
    return parentTask[parentOf[j]];
  }

  /**
   * The transfer cost table: entry [j][t] is the bytes of new particle j's map that task t
   * does not hold yet, 0 when t holds j's parent. Computed once per distinct parent.
   */
  long[][] bytesToMove() {
    long[][] perParent = new long[parentTask.length][];
    long[][] out = new long[parentOf.length][];
    for (int j = 0; j < parentOf.length; j++) {
      int k = parentOf[j];
      if (perParent[k] == null) {
        long[] row = new long[taskCount];
        for (int t = 0; t < taskCount; t++) {
          row[t] = t == parentTask[k] ? 0 : parentMaps[k].bytesMissingFrom(heldSorted[t]);
        }
        perParent[k] = row;
      }
      out[j] = perParent[k];
    }
    return out;
  }
}
