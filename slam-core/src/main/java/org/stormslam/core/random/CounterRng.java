package org.stormslam.core.random;

/**
 * A counter-based random stream: its whole sequence is a pure function of the key
 * (seed, step, index), so a particle's noise at a step is the same wherever and whenever it is
 * drawn — in the serial core or on any ScanMatcher task. Built on the SplitMix64 finaliser; not
 * for cryptography.
 *
 * <p>Instances are cheap and meant to be created per (step, particle) and discarded.
 */
public final class CounterRng {

  private static final long GOLDEN = 0x9E3779B97F4A7C15L;

  private long state;

  /** The stream of particle {@code index} at filter step {@code step}. */
  public CounterRng(long seed, long step, long index) {
    this.state = mix(seed ^ mix(step * GOLDEN + mix(index + GOLDEN)));
  }

  /** A stream keyed by (seed, step) alone, for per-step decisions such as resampling. */
  public static CounterRng forStep(long seed, long step) {
    return new CounterRng(seed, step, -1);
  }

  private static long mix(long z) {
    z = (z ^ (z >>> 30)) * 0xBF58476D1CE4E5B9L;
    z = (z ^ (z >>> 27)) * 0x94D049BB133111EBL;
    return z ^ (z >>> 31);
  }

  public long nextLong() {
    state += GOLDEN;
    return mix(state);
  }

  /** Uniform in [0, 1), 53 bits. */
  public double nextDouble() {
    return (nextLong() >>> 11) * 0x1.0p-53;
  }

  /** Standard normal by the Box–Muller transform (one value per call, no cached pair). */
  public double nextGaussian() {
    double u1 = 1.0 - nextDouble(); // (0, 1]: log is finite
    double u2 = nextDouble();
    return Math.sqrt(-2.0 * Math.log(u1)) * Math.cos(2 * Math.PI * u2);
  }

  /** Zero-mean Gaussian with the given standard deviation (0 gives exactly 0). */
  public double gaussian(double sigma) {
    return sigma == 0 ? 0 : sigma * nextGaussian();
  }
}
