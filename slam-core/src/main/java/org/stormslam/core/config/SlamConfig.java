package org.stormslam.core.config;

import java.util.EnumMap;
import java.util.Map;

/**
 * An immutable set of filter parameters. Start from {@link #defaults()} and override with
 * {@link #with}; every value is range-checked there, with a message that names the key.
 */
public final class SlamConfig {

  private final double[] values;

  private SlamConfig(double[] values) {
    this.values = values;
  }

  public static SlamConfig defaults() {
    double[] v = new double[Parameter.values().length];
    for (Parameter p : Parameter.values()) {
      v[p.ordinal()] = p.defaultValue();
    }
    return new SlamConfig(v);
  }

  /** A copy with one parameter changed. NaN is accepted only where the default is NaN. */
  public SlamConfig with(Parameter p, double value) {
    boolean nanAllowed = Double.isNaN(p.defaultValue());
    if (Double.isNaN(value) ? !nanAllowed : (value < p.min() || value > p.max())) {
      throw new IllegalArgumentException(
          p.name() + ": " + p.format(value) + " is outside [" + p.format(p.min()) + ", "
              + p.format(p.max()) + "]");
    }
    if (p.integral() && !Double.isNaN(value) && value != Math.rint(value)) {
      throw new IllegalArgumentException(p.name() + ": " + value + " is not a whole number");
    }
    double[] v = values.clone();
    v[p.ordinal()] = value;
    return new SlamConfig(v);
  }

  public double get(Parameter p) {
    return values[p.ordinal()];
  }

  /** All values, in declaration order (for logs and the run's config dump). */
  public Map<Parameter, Double> asMap() {
    Map<Parameter, Double> m = new EnumMap<>(Parameter.class);
    for (Parameter p : Parameter.values()) {
      m.put(p, values[p.ordinal()]);
    }
    return m;
  }

  /** Checks relations between parameters that no single range can express. */
  public SlamConfig validated() {
    if (xmax() <= xmin() || ymax() <= ymin()) {
      throw new IllegalArgumentException(
          "xmin/xmax, ymin/ymax: the initial map extent is empty");
    }
    if (!Double.isNaN(get(Parameter.maxRange)) && !Double.isNaN(get(Parameter.maxUrange))
        && get(Parameter.maxUrange) > get(Parameter.maxRange)) {
      throw new IllegalArgumentException("maxUrange: must not exceed maxRange");
    }
    return this;
  }

  public double maxMapExtent() {
    return get(Parameter.maxMapExtent);
  }

  public int particles() {
    return (int) get(Parameter.particles);
  }

  public long seed() {
    return (long) get(Parameter.seed);
  }

  public double delta() {
    return get(Parameter.delta);
  }

  public double xmin() {
    return get(Parameter.xmin);
  }

  public double ymin() {
    return get(Parameter.ymin);
  }

  public double xmax() {
    return get(Parameter.xmax);
  }

  public double ymax() {
    return get(Parameter.ymax);
  }

  /**
   * maxRange for a laser whose rangeMax is given: the configured value, or rangeMax - 0.01 as
   * the ROS node does. (Takes the number, not the laser, so that the configuration does not
   * depend on the sensor package, which depends on it.)
   */
  public double maxRange(double laserRangeMax) {
    double v = get(Parameter.maxRange);
    return Double.isNaN(v) ? laserRangeMax - 0.01 : v;
  }

  /**
   * maxUrange for a laser whose rangeMax is given: the configured value, else maxRange. Never
   * above maxRange.
   */
  public double maxUrange(double laserRangeMax) {
    double v = get(Parameter.maxUrange);
    double maxRange = maxRange(laserRangeMax);
    return Double.isNaN(v) ? maxRange : Math.min(v, maxRange);
  }

  public double sigma() {
    return get(Parameter.sigma);
  }

  public int kernelSize() {
    return (int) get(Parameter.kernelSize);
  }

  public double lstep() {
    return get(Parameter.lstep);
  }

  public double astep() {
    return get(Parameter.astep);
  }

  public int iterations() {
    return (int) get(Parameter.iterations);
  }

  public int maxScoreEvaluations() {
    return (int) get(Parameter.maxScoreEvaluations);
  }

  public double lsigma() {
    return get(Parameter.lsigma);
  }

  public double ogain() {
    return get(Parameter.ogain);
  }

  public int lskip() {
    return (int) get(Parameter.lskip);
  }

  public double minimumScore() {
    return get(Parameter.minimumScore);
  }

  public boolean improvedProposal() {
    return get(Parameter.improvedProposal) != 0;
  }

  public double llsamplerange() {
    return get(Parameter.llsamplerange);
  }

  public double lasamplerange() {
    return get(Parameter.lasamplerange);
  }

  public double correlativeScore() {
    return get(Parameter.correlativeScore);
  }

  public double correlativeLinearWindow() {
    return get(Parameter.correlativeLinearWindow);
  }

  public double correlativeAngularWindow() {
    return get(Parameter.correlativeAngularWindow);
  }

  public boolean calibrateOdometryScale() {
    return get(Parameter.calibrateOdometryScale) != 0;
  }

  public boolean blendDeadReckoning() {
    return get(Parameter.blendDeadReckoning) != 0;
  }

  public double matchBetweenSigma() {
    return get(Parameter.matchBetweenSigma);
  }

  public boolean correlativeAlongTravel() {
    return get(Parameter.correlativeAlongTravel) != 0;
  }

  public double srr() {
    return get(Parameter.srr);
  }

  public double srt() {
    return get(Parameter.srt);
  }

  public double str() {
    return get(Parameter.str);
  }

  public double stt() {
    return get(Parameter.stt);
  }

  public double linearUpdate() {
    return get(Parameter.linearUpdate);
  }

  public double angularUpdate() {
    return get(Parameter.angularUpdate);
  }

  public double temporalUpdate() {
    return get(Parameter.temporalUpdate);
  }

  public boolean matchedTurnUpdate() {
    return get(Parameter.matchedTurnUpdate) != 0;
  }

  public double frozenUpdate() {
    return get(Parameter.frozenUpdate);
  }

  public double odometryTimeOffset() {
    return get(Parameter.odometryTimeOffset);
  }

  public double resampleThreshold() {
    return get(Parameter.resampleThreshold);
  }

  public double occThresh() {
    return get(Parameter.occ_thresh);
  }

  public double mapUpdateInterval() {
    return get(Parameter.map_update_interval);
  }

  @Override
  public boolean equals(Object o) {
    return o instanceof SlamConfig c && java.util.Arrays.equals(values, c.values);
  }

  @Override
  public int hashCode() {
    return java.util.Arrays.hashCode(values);
  }
}
