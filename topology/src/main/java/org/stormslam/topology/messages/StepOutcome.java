package org.stormslam.topology.messages;

import java.util.List;
import java.util.Objects;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.wire.PoseReply.Timing;

/**
 * Resampler → dispatcher: what step {@code step} produced — the best particle's pose, the
 * covariance of the particle cloud (3×3 over x, y, θ, row-major), the resampler's part of the
 * step's timing trace, and the ScanMatcher tasks still taking part (ascending; the dispatcher
 * waits for their ready only). The dispatcher completes the trace and answers the gateway.
 */
public record StepOutcome(String session, long step, Pose2D bestPose, double[] covariance,
    List<Timing> timings, int[] liveTasks) implements SessionMessage {

  public StepOutcome {
    MessageChecks.session(session);
    MessageChecks.step(step);
    Objects.requireNonNull(bestPose, "bestPose");
    if (covariance.length != 9) {
      throw new IllegalArgumentException("covariance needs 9 values, has " + covariance.length);
    }
    covariance = covariance.clone();
    timings = List.copyOf(timings);
    for (int t : liveTasks) {
      MessageChecks.nonNegative(t, "live task");
    }
    liveTasks = liveTasks.clone();
  }

  @Override
  public int[] liveTasks() {
    return liveTasks.clone();
  }

  @Override
  public double[] covariance() {
    return covariance.clone();
  }
}
