package org.stormslam.topology.assign;

import java.util.Arrays;

/**
 * The Hungarian algorithm (Kuhn–Munkres with row/column potentials and shortest augmenting
 * paths, O(n³)) for a square minimum-cost perfect matching, with integer costs so the optimum
 * is exact.
 *
 * <p>The n×n matrix is stored by groups of identical columns: cost(row, column) =
 * {@code groupCost[row][groupOf[column]]}. Any matrix can be given so (one group per column);
 * the expanded assignment matrix, where every slot of a task is one column, needs only p groups
 * per row, which keeps the matrix in the cache.
 *
 * <p>Deterministic: the greedy start and the insertion of the remaining rows go in index order;
 * in the augmenting-path search, among columns of equal reduced cost a free column is taken
 * first (it ends the search), then the lowest index.
 */
final class Hungarian {

  private Hungarian() {}

  /** The column matched to each row in a minimum-cost perfect matching. */
  static int[] solve(long[][] groupCost, int[] groupOf) {
    int n = groupOf.length;
    if (groupCost.length != n) {
      throw new IllegalArgumentException(groupCost.length + " rows but " + n + " columns");
    }
    // 1-based columns and rows; column 0 is the virtual column of the row being inserted.
    long[] u = new long[n + 1];
    long[] v = new long[n + 1];
    int[] rowOfColumn = new int[n + 1];
    int[] way = new int[n + 1];
    long[] minSlack = new long[n + 1];
    boolean[] used = new boolean[n + 1];
    int[] group = new int[n + 1];
    System.arraycopy(groupOf, 0, group, 1, n);
    boolean[] matched = greedyStart(groupCost, group, u, rowOfColumn);
    for (int i = 1; i <= n; i++) {
      if (matched[i]) {
        continue;
      }
      rowOfColumn[0] = i;
      int j0 = 0;
      Arrays.fill(minSlack, Long.MAX_VALUE);
      Arrays.fill(used, false);
      do {
        used[j0] = true;
        int i0 = rowOfColumn[j0];
        long[] costs = groupCost[i0 - 1];
        long ui0 = u[i0];
        long delta = Long.MAX_VALUE;
        int j1 = -1;
        boolean j1Free = false;
        for (int j = 1; j <= n; j++) {
          if (!used[j]) {
            long cur = costs[group[j]] - ui0 - v[j];
            if (cur < minSlack[j]) {
              minSlack[j] = cur;
              way[j] = j0;
            }
            long slack = minSlack[j];
            if (slack < delta || (slack == delta && !j1Free && rowOfColumn[j] == 0)) {
              delta = slack;
              j1 = j;
              j1Free = rowOfColumn[j] == 0;
            }
          }
        }
        for (int j = 0; j <= n; j++) {
          if (used[j]) {
            u[rowOfColumn[j]] += delta;
            v[j] -= delta;
          } else {
            minSlack[j] -= delta;
          }
        }
        j0 = j1;
      } while (rowOfColumn[j0] != 0);
      do {
        int j1 = way[j0];
        rowOfColumn[j0] = rowOfColumn[j1];
        j0 = j1;
      } while (j0 != 0);
    }
    int[] columnOfRow = new int[n];
    for (int j = 1; j <= n; j++) {
      columnOfRow[rowOfColumn[j] - 1] = j - 1;
    }
    return columnOfRow;
  }

  /**
   * The usual initialisation: row potentials at the row minima (column potentials 0, a feasible
   * dual) and each row, in index order, matched to the first free column where its reduced cost
   * is 0. Typically most rows start matched (a particle staying with its parent), and only the
   * others need an augmenting path. O(n²).
   */
  private static boolean[] greedyStart(
      long[][] groupCost, int[] group, long[] u, int[] rowOfColumn) {
    int n = groupCost.length;
    boolean[] matched = new boolean[n + 1];
    for (int i = 1; i <= n; i++) {
      long[] costs = groupCost[i - 1];
      long min = Long.MAX_VALUE;
      for (long c : costs) {
        min = Math.min(min, c);
      }
      u[i] = min;
      for (int j = 1; j <= n && !matched[i]; j++) {
        if (rowOfColumn[j] == 0 && costs[group[j]] == min) {
          rowOfColumn[j] = i;
          matched[i] = true;
        }
      }
    }
    return matched;
  }
}
