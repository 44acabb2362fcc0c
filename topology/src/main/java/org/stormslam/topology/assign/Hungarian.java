package org.stormslam.topology.assign;

import java.util.Arrays;

/**
 * The Hungarian algorithm (Kuhn–Munkres with row/column potentials and shortest augmenting
 * paths, O(n³)) for a square minimum-cost perfect matching. Integer costs, so the optimum is
 * exact. Deterministic: the greedy start and the insertion of the remaining rows go in index order and, among columns of equal reduced
 * cost, the lowest index is taken.
 */
final class Hungarian {

  /** The cost of matching a row with a column. */
  interface Costs {
    long cost(int row, int column);
  }

  private Hungarian() {}

  /**
   * The usual initialisation: row potentials at the row minima (column potentials 0, a feasible
   * dual) and each row, in index order, matched to the first free column where its reduced cost
   * is 0. Typically most rows start matched (a particle staying with its parent), and only the
   * others need an augmenting path. O(n²).
   */
  private static boolean[] greedyStart(int n, Costs costs, long[] u, int[] rowOfColumn) {
    boolean[] matched = new boolean[n + 1];
    for (int i = 1; i <= n; i++) {
      long min = Long.MAX_VALUE;
      for (int j = 0; j < n; j++) {
        min = Math.min(min, costs.cost(i - 1, j));
      }
      u[i] = min;
      for (int j = 1; j <= n && !matched[i]; j++) {
        if (rowOfColumn[j] == 0 && costs.cost(i - 1, j - 1) == min) {
          rowOfColumn[j] = i;
          matched[i] = true;
        }
      }
    }
    return matched;
  }

  /** The column matched to each of the {@code n} rows in a minimum-cost perfect matching. */
  static int[] solve(int n, Costs costs) {
    // 1-based arrays; index 0 is the virtual column of the row being inserted.
    long[] u = new long[n + 1];
    long[] v = new long[n + 1];
    int[] rowOfColumn = new int[n + 1];
    int[] way = new int[n + 1];
    long[] minSlack = new long[n + 1];
    boolean[] used = new boolean[n + 1];
    boolean[] matched = greedyStart(n, costs, u, rowOfColumn);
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
        long delta = Long.MAX_VALUE;
        int j1 = -1;
        long ui0 = u[i0];
        for (int j = 1; j <= n; j++) {
          if (!used[j]) {
            long cur = costs.cost(i0 - 1, j - 1) - ui0 - v[j];
            if (cur < minSlack[j]) {
              minSlack[j] = cur;
              way[j] = j0;
            }
            if (minSlack[j] < delta) {
              delta = minSlack[j];
              j1 = j;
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
}
