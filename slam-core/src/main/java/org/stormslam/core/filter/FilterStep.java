package org.stormslam.core.filter;

import java.util.ArrayList;
import java.util.List;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;

/**
 * The serial part of one filter step, over the values of all particles in global index order:
 * normalise the weights, the effective sample size, the pose estimate, the best particle, and
 * whether and from which parents to resample. The serial core ({@link SlamProcessor}) and the
 * topology's ResamplingBolt both decide through this one class, so the distributed filter
 * cannot drift from the serial one.
 */
public final class FilterStep {

  private final double ogain;
  private final double resampleThreshold;
  private final long seed;
  private final Resampler resampler;

  public FilterStep(SlamConfig config) {
    this(config, new LowVarianceResampler());
  }

  public FilterStep(SlamConfig config, Resampler resampler) {
    this.ogain = config.ogain();
    this.resampleThreshold = config.resampleThreshold();
    this.seed = config.seed();
    this.resampler = resampler;
  }

  /**
   * What step {@code step} decided.
   *
   * @param weights the normalised weights, in global index order
   * @param best the particle with the largest weightSum before resampling
   * @param bestPose its pose: the step's answer
   * @param parents the parent of each new particle; null when the step did not resample
   * @param bestDescendant the best particle after resampling (= {@code best} without one)
   */
  public record Decision(
      double[] weights,
      double neff,
      PoseEstimate estimate,
      int best,
      Pose2D bestPose,
      int[] parents,
      int bestDescendant) {

    public boolean resampled() {
      return parents != null;
    }
  }

  /**
   * Decides step {@code step} (0-based count of processed readings).
   *
   * @param values particle i's value at index i; null for a particle whose task was lost, which
   *     then has weight 0: never drawn, never the best
   * @param forceResample resample whatever Neff says (a lost task's particles must be replaced)
   */
  public Decision decide(long step, ParticleValue[] values, boolean forceResample) {
    int n = values.length;
    double[] logWeights = new double[n];
    double[] weightSums = new double[n];
    List<Pose2D> poses = new ArrayList<>(n);
    for (int i = 0; i < n; i++) {
      ParticleValue v = values[i];
      logWeights[i] = v == null ? Double.NEGATIVE_INFINITY : v.logWeight();
      weightSums[i] = v == null ? Double.NEGATIVE_INFINITY : v.weightSum();
      poses.add(v == null ? Pose2D.ZERO : v.pose());
    }
    double[] weights = Weights.normalize(logWeights, ogain);
    double neff = Weights.neff(weights);
    PoseEstimate estimate = PoseEstimate.of(poses, weights);
    int best = Weights.best(weightSums);
    // GMapping never resamples on its first processed reading
    boolean resample = forceResample || (step > 0 && neff < resampleThreshold * n);
    if (!resample) {
      return new Decision(weights, neff, estimate, best, poses.get(best), null, best);
    }
    int[] parents = resampler.parents(weights, seed, step);
    double[] descendantSums = new double[n];
    for (int j = 0; j < n; j++) {
      descendantSums[j] = weightSums[parents[j]];
    }
    return new Decision(weights, neff, estimate, best, poses.get(best), parents,
        Weights.best(descendantSums));
  }
}
