package org.stormslam.topology.assign;

/**
 * Reassigns particles to tasks after resampling so that the fewest map bytes move, under a
 * balanced partition: every task gets ⌊N/p⌋ or ⌈N/p⌉ particles.
 *
 * <p>Which tasks take the N mod p extra particles is part of the optimisation. Each task is
 * expanded into ⌊N/p⌋ mandatory slots plus, when N mod p ≠ 0, one optional slot; p − (N mod p)
 * dummy rows may take only optional slots (at cost 0), so exactly N mod p optional slots go to
 * real particles. The square matrix has N + p − (N mod p) rows when N mod p ≠ 0, else N.
 *
 * <p>Cost of particle j on task t: {@code (bytes × (N + 1) + moved)}, where bytes are those of
 * j's map that t lacks (0 on its parent's task) and moved is 1 when t is not the parent's task.
 * So bytes are minimised first and, among assignments moving as many bytes, the one relocating
 * the fewest particles wins (each relocation also costs messages). Remaining ties are broken by
 * the algorithm's fixed scan order: the same problem always yields the same assignment.
 *
 * <p>The cost is per particle: two siblings moving to the same task are charged twice, though
 * the transport may send shared patches once. That keeps the problem a linear assignment.
 */
public final class HungarianAssignment {

  private HungarianAssignment() {}

  public static Assignment assign(ReassignmentProblem problem) {
    int n = problem.particleCount();
    int p = problem.taskCount();
    if (n == 0) {
      return new Assignment(new int[0], 0, 0);
    }
    long[][] bytes = problem.bytesToMove();
    long[][] cost = new long[n][p];
    long total = 0;
    for (int j = 0; j < n; j++) {
      long rowMax = 0;
      for (int t = 0; t < p; t++) {
        long moved = t == problem.homeTask(j) ? 0 : 1;
        cost[j][t] = Math.addExact(Math.multiplyExact(bytes[j][t], n + 1L), moved);
        rowMax = Math.max(rowMax, cost[j][t]);
      }
      total = Math.addExact(total, rowMax);
    }
    int base = n / p;
    int extra = n % p;
    int slotsPerTask = base + (extra == 0 ? 0 : 1);
    int size = p * slotsPerTask;
    // Dearer than any assignment that keeps dummies on optional slots.
    long forbidden = Math.addExact(total, 1);
    // Column groups: 2t = the mandatory slots of task t, 2t + 1 = its optional slot.
    int[] groupOf = new int[size];
    for (int c = 0; c < size; c++) {
      boolean optional = extra != 0 && c % slotsPerTask == base;
      groupOf[c] = 2 * (c / slotsPerTask) + (optional ? 1 : 0);
    }
    long[][] groupCost = new long[size][2 * p];
    for (int row = 0; row < size; row++) {
      for (int t = 0; t < p; t++) {
        groupCost[row][2 * t] = row < n ? cost[row][t] : forbidden;
        groupCost[row][2 * t + 1] = row < n ? cost[row][t] : 0;
      }
    }
    int[] columnOfRow = Hungarian.solve(groupCost, groupOf);
    int[] taskOf = new int[n];
    long bytesMoved = 0;
    int particlesMoved = 0;
    for (int j = 0; j < n; j++) {
      int t = columnOfRow[j] / slotsPerTask;
      taskOf[j] = t;
      bytesMoved += bytes[j][t];
      if (t != problem.homeTask(j)) {
        particlesMoved++;
      }
    }
    return new Assignment(taskOf, bytesMoved, particlesMoved);
  }
}
