package org.stormslam.core.wire;

import java.util.List;
import org.stormslam.core.geometry.Pose2D;

/**
 * The best pose after a filter step, answering the scan with {@code sequence}.
 *
 * @param covariance 3×3 over (x, y, theta), row-major, 9 finite values
 * @param timings the step's timing trace, in order (milliseconds)
 */
public record PoseReply(
    String session,
    long step,
    long sequence,
    Pose2D pose,
    double[] covariance,
    List<Timing> timings)
    implements WireMessage {

  /** One entry of the timing trace. */
  public record Timing(String name, double millis) {
    public Timing {
      WireMessage.checkName("timing name", name, WireFormat.MAX_TIMING_NAME_BYTES);
      if (!Double.isFinite(millis)) {
        throw new IllegalArgumentException("timing " + name + " is not finite: " + millis);
      }
    }
  }

  public PoseReply {
    WireMessage.checkName("session", session, WireFormat.MAX_SESSION_BYTES);
    WireMessage.checkCounter("step", step);
    WireMessage.checkCounter("sequence", sequence);
    if (pose == null || !pose.isFinite()) {
      throw new IllegalArgumentException("pose is not finite: " + pose);
    }
    if (covariance.length != 9) {
      throw new IllegalArgumentException("covariance needs 9 values, has " + covariance.length);
    }
    for (double c : covariance) {
      if (!Double.isFinite(c)) {
        throw new IllegalArgumentException("covariance is not finite");
      }
    }
    if (timings.size() > WireFormat.MAX_TIMINGS) {
      throw new IllegalArgumentException(timings.size() + " timings, limit " + WireFormat.MAX_TIMINGS);
    }
    covariance = covariance.clone();
    timings = List.copyOf(timings);
  }

  @Override
  public double[] covariance() {
    return covariance.clone();
  }
}
