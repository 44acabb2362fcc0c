package org.stormslam.topology.step;

/**
 * A session's scan-rate limit: a token bucket that holds a second's worth of scans and refills
 * at {@code perSecond}. A gateway at any sustained rate below it, with bursts of up to a second's
 * worth, is never refused; what floods beyond it is (wall-clock time: the limit protects the
 * service, it is not part of the filter's result).
 */
public final class ScanRate {

  private final double perSecond;
  private double tokens;
  private long lastNanos;
  private boolean started;

  public ScanRate(double perSecond) {
    if (!(perSecond >= 1)) {
      throw new IllegalArgumentException("a scan rate limit of at least 1 a second: " + perSecond);
    }
    this.perSecond = perSecond;
    this.tokens = perSecond;
  }

  public double perSecond() {
    return perSecond;
  }

  /** Whether a scan arriving at {@code nowNanos} (System.nanoTime) is within the limit. */
  public boolean admit(long nowNanos) {
    if (started) {
      tokens = Math.min(perSecond, tokens + (nowNanos - lastNanos) * 1e-9 * perSecond);
    }
    started = true;
    lastNanos = nowNanos;
    if (tokens >= 1) {
      tokens -= 1;
      return true;
    }
    return false;
  }
}
