package org.stormslam.core.filter;

/**
 * The weight arithmetic of a filter step, over all particles in global index order: GMapping's
 * normalisation, the effective sample size and the best particle. {@link FilterStep} is where
 * they are used.
 */
public final class Weights {

  private Weights() {}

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
