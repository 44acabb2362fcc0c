package org.stormslam.core.bench;

import java.util.List;

/** The median the benchmarks report, the same as Python's {@code statistics.median}. */
public final class Median {

  private Median() {}

  /** The middle value, or the mean of the middle two; NaN for none. */
  public static double of(List<Double> xs) {
    double[] a = xs.stream().mapToDouble(Double::doubleValue).sorted().toArray();
    if (a.length == 0) {
      return Double.NaN;
    }
    int m = a.length / 2;
    return a.length % 2 == 1 ? a[m] : (a[m - 1] + a[m]) / 2;
  }
}
