package org.stormslam.topology.assign;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.Arrays;
import java.util.SplittableRandom;
import org.junit.jupiter.api.Test;

class HungarianAssignmentTest {

  private static MapFootprint map(long... idSizePairs) {
    long[] ids = new long[idSizePairs.length / 2];
    int[] sizes = new int[ids.length];
    for (int k = 0; k < ids.length; k++) {
      ids[k] = idSizePairs[2 * k];
      sizes[k] = (int) idSizePairs[2 * k + 1];
    }
    return new MapFootprint(ids, sizes);
  }

  @Test
  void movesTheCheapestSiblingsToTheUnderfullTask() {
    // Both parents on task 0; task 1 holds patch 1. Parent 0 lacks 200 bytes there, parent 1 50.
    ReassignmentProblem problem = new ReassignmentProblem(
        2, new int[] {0, 0, 1, 1}, new int[] {0, 0},
        new MapFootprint[] {map(1, 100, 2, 100), map(1, 100, 3, 50)},
        new long[][] {{1, 2, 3}, {1}});
    Assignment a = HungarianAssignment.assign(problem);
    assertArrayEquals(new int[] {0, 0, 1, 1}, a.taskOfParticle());
    assertEquals(100, a.bytesMoved());
    assertEquals(2, a.particlesMoved());
  }

  @Test
  void theExtraParticleGoesWhereItCostsNothing() {
    // N = 3, p = 2: task 0 already holds two parents, so it takes the extra particle.
    ReassignmentProblem problem = new ReassignmentProblem(
        2, new int[] {0, 1, 2}, new int[] {0, 0, 1},
        new MapFootprint[] {map(1, 10), map(2, 10), map(3, 10)},
        new long[][] {{1, 2}, {3}});
    Assignment a = HungarianAssignment.assign(problem);
    assertArrayEquals(new int[] {0, 0, 1}, a.taskOfParticle());
    assertEquals(0, a.bytesMoved());
    assertEquals(0, a.particlesMoved());
  }

  @Test
  void amongEqualByteCostsFewerRelocationsWin() {
    // Both tasks hold every patch, so any assignment moves 0 bytes; staying moves no particle.
    ReassignmentProblem problem = new ReassignmentProblem(
        2, new int[] {1, 0}, new int[] {1, 0},
        new MapFootprint[] {map(1, 10), map(1, 10)},
        new long[][] {{1}, {1}});
    Assignment a = HungarianAssignment.assign(problem);
    assertArrayEquals(new int[] {0, 1}, a.taskOfParticle());
    assertEquals(0, a.particlesMoved());
  }

  @Test
  void fewerParticlesThanTasksGivesAtMostOnePerTask() {
    ReassignmentProblem problem = new ReassignmentProblem(
        3, new int[] {0, 0}, new int[] {2},
        new MapFootprint[] {map(7, 40)}, new long[][] {{}, {7}, {7}});
    Assignment a = HungarianAssignment.assign(problem);
    int[] tasks = a.taskOfParticle();
    Arrays.sort(tasks); // the siblings are interchangeable: one stays, one goes to task 1
    assertArrayEquals(new int[] {1, 2}, tasks);
    assertEquals(0, a.bytesMoved());
    assertEquals(1, a.particlesMoved());
  }

  @Test
  void noParticlesNoWork() {
    Assignment a = HungarianAssignment.assign(new ReassignmentProblem(
        2, new int[0], new int[0], new MapFootprint[0], new long[][] {{}, {}}));
    assertEquals(0, a.taskOfParticle().length);
  }

  @Test
  void refusesInconsistentProblems() {
    MapFootprint[] one = {map(1, 1)};
    assertThrows(IllegalArgumentException.class, () -> new ReassignmentProblem(
        2, new int[] {0}, new int[] {2}, one, new long[][] {{}, {}}));
    assertThrows(IllegalArgumentException.class, () -> new ReassignmentProblem(
        2, new int[] {1}, new int[] {0}, one, new long[][] {{}, {}}));
    assertThrows(IllegalArgumentException.class, () -> new ReassignmentProblem(
        2, new int[] {0}, new int[] {0}, one, new long[][] {{}}));
    assertThrows(IllegalArgumentException.class,
        () -> new MapFootprint(new long[] {1}, new int[] {-1}));
  }

  @Test
  void matchesBruteForceOnRandomSmallProblems() {
    SplittableRandom rng = new SplittableRandom(20261213L);
    int checked = 0;
    for (int n = 1; n <= 7; n++) {
      for (int p = 1; p <= 3; p++) {
        for (int trial = 0; trial < 25; trial++) {
          ReassignmentProblem problem = RandomProblems.generate(rng, n, p, 12, trial % 5 == 0);
          Assignment a = HungarianAssignment.assign(problem);
          assertBalanced(a.taskOfParticle(), p);
          long[][] bytes = problem.bytesToMove();
          assertEquals(bytesOf(a.taskOfParticle(), bytes), a.bytesMoved());
          long[] best = BruteForce.minimum(problem, bytes);
          assertEquals(best[0], a.bytesMoved(), "bytes, n=" + n + " p=" + p + " trial=" + trial);
          assertEquals(best[1], a.particlesMoved(), "moves, n=" + n + " p=" + p);
          checked++;
        }
      }
    }
    assertEquals(7 * 3 * 25, checked);
  }

  @Test
  void sameProblemSameAssignment() {
    ReassignmentProblem problem = RandomProblems.generate(new SplittableRandom(5), 40, 4, 60);
    assertArrayEquals(
        HungarianAssignment.assign(problem).taskOfParticle(),
        HungarianAssignment.assign(problem).taskOfParticle());
  }

  private static void assertBalanced(int[] taskOf, int p) {
    int[] count = new int[p];
    for (int t : taskOf) {
      count[t]++;
    }
    int lo = taskOf.length / p;
    for (int c : count) {
      assertTrue(c == lo || c == lo + 1, "unbalanced: " + Arrays.toString(count));
    }
  }

  private static long bytesOf(int[] taskOf, long[][] bytes) {
    long sum = 0;
    for (int j = 0; j < taskOf.length; j++) {
      sum += bytes[j][taskOf[j]];
    }
    return sum;
  }

  /** Every balanced assignment, lexicographic minimum of (bytes, particles moved). */
  private static final class BruteForce {
    static long[] minimum(ReassignmentProblem problem, long[][] bytes) {
      int n = problem.particleCount();
      int p = problem.taskCount();
      long[] best = {Long.MAX_VALUE, Long.MAX_VALUE};
      int[] taskOf = new int[n];
      int combinations = (int) Math.pow(p, n);
      for (int code = 0; code < combinations; code++) {
        int rest = code;
        int[] count = new int[p];
        for (int j = 0; j < n; j++) {
          taskOf[j] = rest % p;
          rest /= p;
          count[taskOf[j]]++;
        }
        boolean balanced = true;
        for (int c : count) {
          balanced &= c == n / p || c == n / p + 1;
        }
        if (!balanced) {
          continue;
        }
        long b = bytesOf(taskOf, bytes);
        long moved = 0;
        for (int j = 0; j < n; j++) {
          moved += taskOf[j] == problem.homeTask(j) ? 0 : 1;
        }
        if (b < best[0] || (b == best[0] && moved < best[1])) {
          best[0] = b;
          best[1] = moved;
        }
      }
      return best;
    }
  }
}
