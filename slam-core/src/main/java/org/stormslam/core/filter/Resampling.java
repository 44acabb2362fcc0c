package org.stormslam.core.filter;

/**
 * The serial part of a filter step, done over all particles in global index order: weight
 * normalisation, the effective sample size and low-variance (systematic) resampling.
 */
public final class Resampling {

  private Resampling() {}

  /**
   * GMapping's normalisation: {@code w_i = exp((logw_i − max) / (ogain·N))}, divided by their sum.
   * The ogain·N divisor flattens the weights so that one reading cannot wipe out the filter.
   */
  public static double[] normalize(double[] logWeights, double ogain) {
    int n = logWeights.length;
    double max = Double.NEGATIVE_INFINITY;
    for (double l : logWeights) {
      max = Math.max(max, l);
    }
    double gain = 1.0 / (ogain * n);
    double[] w = new double[n];
    double sum = 0;
    for (int i = 0; i < n; i++) {
      w[i] = Math.exp(gain * (logWeights[i] - max));
      sum += w[i];
    }
    for (int i = 0; i < n; i++) {
      w[i] /= sum;
    }
    return w;
  }

  /** Neff = 1 / Σ w_i² of normalised weights. */
  public static double neff(double[] weights) {
    double s = 0;
    for (double w : weights) {
      s += w * w;
    }
    return 1.0 / s;
  }

  /**
   * Low-variance resampling: N equally spaced pointers, the first at {@code u}·(1/N) with
   * u ∈ [0, 1), walked once over the cumulative weights. Returns, for each new particle, the
   * index of its parent, in ascending order. A particle of weight 0 is never drawn.
   */
  public static int[] lowVariance(double[] weights, double u) {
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

  /** Index of the largest weightSum (the lowest index among equals). */
  public static int best(double[] weightSums) {
    int best = 0;
    for (int i = 1; i < weightSums.length; i++) {
      if (weightSums[i] > weightSums[best]) {
        best = i;
      }
    }
    return best;
  }
}
