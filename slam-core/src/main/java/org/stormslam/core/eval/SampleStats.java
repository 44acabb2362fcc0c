package org.stormslam.core.eval;

/**
 * Running mean and sample standard deviation (n − 1), by Welford's update, which stays accurate
 * when the values are large and their spread small. NaN when undefined (no value; one value for
 * the deviation).
 */
final class SampleStats {

  private int count;
  private double mean;
  private double sumSquaredDeviations;

  void add(double x) {
    count++;
    double d = x - mean;
    mean += d / count;
    sumSquaredDeviations += d * (x - mean);
  }

  int count() {
    return count;
  }

  double mean() {
    return count == 0 ? Double.NaN : mean;
  }

  double std() {
    return count < 2 ? Double.NaN : Math.sqrt(sumSquaredDeviations / (count - 1));
  }
}
