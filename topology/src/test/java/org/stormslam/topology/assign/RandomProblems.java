package org.stormslam.topology.assign;

import java.util.SplittableRandom;
import java.util.stream.IntStream;

/**
 * Random reassignment problems shaped like the filter's: parents spread over tasks, maps that
 * share patches (common ancestry), each task holding its parents' patches and some others.
 */
public final class RandomProblems {

  private RandomProblems() {}

  /** Resampling that kept many parents: children drawn with a skew towards low indices. */
  public static ReassignmentProblem generate(
      SplittableRandom rng, int n, int p, int patchesPerMap) {
    return generate(rng, n, p, patchesPerMap, false);
  }

  /**
   * With {@code oneParent}, resampling after a degenerate step: every child descends from one
   * parent, so (p − 1)/p of them must leave its task, all with the same costs.
   */
  public static ReassignmentProblem generate(
      SplittableRandom rng, int n, int p, int patchesPerMap, boolean oneParent) {
    int pool = patchesPerMap * 3;
    int[] sizeOf = new int[pool];
    for (int id = 0; id < pool; id++) {
      sizeOf[id] = 200 + rng.nextInt(16_000);
    }
    int[] parentTask = new int[n];
    MapFootprint[] maps = new MapFootprint[n];
    boolean[][] held = new boolean[p][pool];
    for (int k = 0; k < n; k++) {
      parentTask[k] = rng.nextInt(p);
      int count = 1 + rng.nextInt(patchesPerMap);
      long[] ids = new long[count];
      int[] sizes = new int[count];
      int start = rng.nextInt(pool);
      for (int m = 0; m < count; m++) {
        int id = (start + m) % pool;
        ids[m] = id;
        sizes[m] = sizeOf[id];
        held[parentTask[k]][id] = true;
      }
      maps[k] = new MapFootprint(ids, sizes);
    }
    long[][] patchesHeld = new long[p][];
    for (int t = 0; t < p; t++) {
      for (int id = 0; id < pool; id++) {
        held[t][id] |= rng.nextInt(8) == 0;
      }
      boolean[] row = held[t];
      patchesHeld[t] = IntStream.range(0, pool).filter(id -> row[id]).asLongStream().toArray();
    }
    int[] parentOf = new int[n];
    for (int j = 0; j < n; j++) {
      // resampling favours few parents: draw from a skewed distribution
      parentOf[j] = oneParent ? 0 : (int) (n * Math.pow(rng.nextDouble(), 2));
    }
    return new ReassignmentProblem(p, parentOf, parentTask, maps, patchesHeld);
  }
}
