package org.stormslam.topology.step;

import java.util.ArrayList;
import java.util.Arrays;
import java.util.HashMap;
import java.util.List;
import java.util.Map;
import java.util.SortedSet;
import org.stormslam.core.filter.ParticleValue;
import org.stormslam.topology.assign.Assignment;
import org.stormslam.topology.assign.HungarianAssignment;
import org.stormslam.topology.assign.MapFootprint;
import org.stormslam.topology.assign.ReassignmentProblem;
import org.stormslam.topology.messages.AssignmentMessage;

/**
 * Where the particles of a resampled generation live: the Hungarian assignment over the live
 * tasks (cost = patches of the parent's map the destination does not hold), the broadcast that
 * tells every task, and the values each task must receive for the particles that move in.
 */
final class Reassignment {

  /** Nominal wire size of a patch, the unit of the reassignment cost (bytes moved). */
  static final int NOMINAL_PATCH_BYTES = 2048;

  /** The plan: the broadcast, the values per destination task, and its cost. */
  record Plan(AssignmentMessage broadcast, Map<Integer, List<ParticleValue>> movingIn,
      int particlesMoved, double assignmentMs) {}

  private Reassignment() {}

  /**
   * @param parents the parent of each new particle
   * @param values the old particles' values (null: lost)
   * @param patchIds the patch ids of each old particle's map
   * @param taskOf the task that holds each old particle
   */
  static Plan plan(String session, long step, int taskCount, SortedSet<Integer> live,
      int[] parents, ParticleValue[] values, long[][] patchIds, int[] taskOf) {
    int n = parents.length;
    long[][] held = heldByTask(taskCount, taskOf, patchIds);
    long a0 = System.nanoTime();
    Assignment a = assign(taskCount, live, parents, taskOf, patchIds, held);
    double assignmentMs = (System.nanoTime() - a0) / 1e6;
    int[] newTask = a.taskOfParticle();
    List<long[]> missing = new ArrayList<>(n);
    Map<Integer, List<ParticleValue>> movingIn = new HashMap<>();
    for (int j = 0; j < n; j++) {
      int k = parents[j];
      if (newTask[j] == taskOf[k]) {
        missing.add(new long[0]);
      } else {
        missing.add(notIn(patchIds[k], held[newTask[j]]));
        ParticleValue pv = values[k];
        movingIn.computeIfAbsent(newTask[j], x -> new ArrayList<>())
            .add(new ParticleValue(j, pv.pose(), 0, pv.weightSum(), pv.node()));
      }
    }
    return new Plan(new AssignmentMessage(session, step, newTask, parents, missing), movingIn,
        a.particlesMoved(), assignmentMs);
  }

  /** The Hungarian assignment over the live tasks (numbered 0 … L−1 for the solver). */
  private static Assignment assign(int taskCount, SortedSet<Integer> live, int[] parents,
      int[] taskOf, long[][] patchIds, long[][] held) {
    int n = parents.length;
    int[] liveIds = live.stream().mapToInt(Integer::intValue).toArray();
    int[] slotOf = new int[taskCount];
    long[][] liveHeld = new long[liveIds.length][];
    for (int k = 0; k < liveIds.length; k++) {
      slotOf[liveIds[k]] = k;
      liveHeld[k] = held[liveIds[k]];
    }
    MapFootprint[] maps = new MapFootprint[n];
    int[] parentSlot = new int[n];
    for (int k = 0; k < n; k++) {
      int[] sizes = new int[patchIds[k].length];
      Arrays.fill(sizes, NOMINAL_PATCH_BYTES);
      maps[k] = new MapFootprint(patchIds[k], sizes);
      parentSlot[k] = slotOf[taskOf[k]];
    }
    Assignment a = HungarianAssignment.assign(new ReassignmentProblem(liveIds.length, parents,
        parentSlot, maps, liveHeld));
    int[] tasks = a.taskOfParticle();
    for (int j = 0; j < n; j++) {
      tasks[j] = liveIds[tasks[j]];
    }
    return new Assignment(tasks, a.bytesMoved(), a.particlesMoved());
  }

  /** The distinct patch ids each task holds, sorted. */
  private static long[][] heldByTask(int taskCount, int[] taskOf, long[][] patchIds) {
    long[][] held = new long[taskCount][];
    for (int t = 0; t < taskCount; t++) {
      int total = 0;
      for (int k = 0; k < taskOf.length; k++) {
        if (taskOf[k] == t) {
          total += patchIds[k].length;
        }
      }
      long[] all = new long[total];
      int at = 0;
      for (int k = 0; k < taskOf.length; k++) {
        if (taskOf[k] == t) {
          System.arraycopy(patchIds[k], 0, all, at, patchIds[k].length);
          at += patchIds[k].length;
        }
      }
      held[t] = Arrays.stream(all).sorted().distinct().toArray();
    }
    return held;
  }

  private static long[] notIn(long[] ids, long[] sorted) {
    return Arrays.stream(ids).filter(id -> Arrays.binarySearch(sorted, id) < 0).toArray();
  }
}
