package org.stormslam.topology.messages;

import java.util.List;
import java.util.Objects;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.wire.PoseReply.Timing;

/**
 * Resampler → dispatcher: what step {@code step} produced — the best particle's pose, the
 * covariance of the particle cloud (3×3 over x, y, θ, row-major) and the resampler's part of
 * the step's timing trace. The dispatcher completes the trace and answers the gateway.
 */
public record StepOutcome(
    String session, long step, Pose2D bestPose, double[] covariance, List<Timing> timings) {

  public StepOutcome {
    MessageChecks.session(session);
    MessageChecks.step(step);
    Objects.requireNonNull(bestPose, "bestPose");
    if (covariance.length != 9) {
      throw new IllegalArgumentException("covariance needs 9 values, has " + covariance.length);
    }
    covariance = covariance.clone();
    timings = List.copyOf(timings);
  }

  @Override
  public double[] covariance() {
    return covariance.clone();
  }
}
