package org.stormslam.core.filter;

import org.stormslam.core.random.CounterRng;

/**
 * Low-variance (systematic) resampling, as GMapping does it: N equally spaced pointers, the
 * first at u·(Σw/N) with u ∈ [0, 1) drawn from the step's generator, walked once over the
 * cumulative weights. Each particle gets ⌊N·w⌋ or ⌈N·w⌉ copies.
 */
public final class LowVarianceResampler implements Resampler {

  @Override
  public int[] parents(double[] weights, long seed, long step) {
    return parents(weights, CounterRng.forStep(seed, step).nextDouble());
  }

  /** The pointers' walk for a given offset {@code u} ∈ [0, 1). */
  static int[] parents(double[] weights, double u) {
    int n = weights.length;
    double total = 0;
    for (double w : weights) {
      total += w;
    }
    double interval = total / n;
    double target = u * interval;
    int[] parents = new int[n];
    double cumulative = 0;
    int j = 0;
    for (int i = 0; i < n && j < n; i++) {
      cumulative += weights[i];
      while (j < n && cumulative > target) {
        parents[j++] = i;
        target += interval;
      }
    }
    // Rounding can leave the last pointers just beyond the total: they take the last particle
    // that has weight (particles of a lost task have none and must not be drawn).
    int last = n - 1;
    while (last > 0 && !(weights[last] > 0)) {
      last--;
    }
    while (j < n) {
      parents[j++] = last;
    }
    return parents;
  }
}
