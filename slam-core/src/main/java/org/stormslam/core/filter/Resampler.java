package org.stormslam.core.filter;

/**
 * A resampling strategy: which particles the next generation descends from. {@link FilterStep}
 * calls it when the effective sample size drops below the threshold; low-variance
 * ({@link LowVarianceResampler}) is GMapping's, and the default.
 *
 * <p>Contract (checked for every implementation by {@code ResamplerContract}):
 * <ul>
 *   <li>returns N parent indices for N weights, each in [0, N), in ascending order (so the
 *       descendants of one parent sit next to each other, and reassignment can keep them on
 *       the parent's task);
 *   <li>a particle of weight 0 is never drawn (the particles of a lost task have weight 0);
 *   <li>weights need not be normalised; only their proportions count;
 *   <li>unbiased: over many draws particle i gets N·w_i/Σw copies on average;
 *   <li>a pure function of (weights, seed, step): its randomness comes from
 *       {@link org.stormslam.core.random.CounterRng} keyed by (seed, step), never from shared
 *       state, so the distributed filter draws exactly what the serial one draws.
 * </ul>
 */
public interface Resampler {

  /** The parent of each new particle, for the step {@code step} of a run seeded {@code seed}. */
  int[] parents(double[] weights, long seed, long step);
}
