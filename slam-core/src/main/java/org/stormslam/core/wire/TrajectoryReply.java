package org.stormslam.core.wire;

import java.util.Arrays;
import org.stormslam.core.geometry.Pose2D;

/**
 * The best particle's smoothed trajectory after filter step {@code step}: its corrected pose for
 * the scan of each sequence (the path the serial core writes as trajectory.tum).
 *
 * <p>A <em>settled</em> one was built when the session went quiet (no new step for a while), with
 * every refinement the serial core makes at the end of a run (the readings between processed ones
 * matched on the map, matchBetweenSigma); the ones built while steps keep coming are dead-reckoned
 * between processed readings (cheap enough to send with every map). A gateway writes the settled
 * trajectory of its last step. Written as type 4 (provisional) or 7 (settled), the same layout.
 *
 * <p>The arrays are copied in and out; use {@link #size()}, {@link #sequence(int)} and {@link
 * #pose(int)} to read entries without copying.
 *
 * @param sequences scan sequences, strictly increasing, each below 2^63
 * @param poses the pose (finite, map frame) for the sequence at the same index
 */
public record TrajectoryReply(
    String session, long step, long[] sequences, Pose2D[] poses, boolean settled)
    implements WireMessage {

  /** A provisional trajectory. */
  public TrajectoryReply(String session, long step, long[] sequences, Pose2D[] poses) {
    this(session, step, sequences, poses, false);
  }

  public TrajectoryReply {
    WireMessage.checkName("session", session, WireFormat.MAX_SESSION_BYTES);
    WireMessage.checkCounter("step", step);
    sequences = sequences.clone();
    poses = poses.clone();
    if (sequences.length != poses.length) {
      throw new IllegalArgumentException(
          sequences.length + " sequences but " + poses.length + " poses");
    }
    if (sequences.length > WireFormat.MAX_TRAJECTORY_POSES) {
      throw new IllegalArgumentException(
          sequences.length + " poses, limit " + WireFormat.MAX_TRAJECTORY_POSES);
    }
    for (int i = 0; i < sequences.length; i++) {
      WireMessage.checkCounter("sequence", sequences[i]);
      if (i > 0 && sequences[i] <= sequences[i - 1]) {
        throw new IllegalArgumentException(
            "sequences must increase: " + sequences[i - 1] + " then " + sequences[i]);
      }
      if (poses[i] == null || !poses[i].isFinite()) {
        throw new IllegalArgumentException(
            "pose of sequence " + sequences[i] + " is not finite: " + poses[i]);
      }
    }
  }

  /** Number of poses. */
  public int size() {
    return sequences.length;
  }

  /** The sequence of entry {@code i}. */
  public long sequence(int i) {
    return sequences[i];
  }

  /** The pose of entry {@code i}. */
  public Pose2D pose(int i) {
    return poses[i];
  }

  @Override
  public long[] sequences() {
    return sequences.clone();
  }

  @Override
  public Pose2D[] poses() {
    return poses.clone();
  }

  @Override
  public String toString() {
    return "TrajectoryReply[session=" + session + ", step=" + step
        + (settled ? ", settled" : "") + ", size=" + size()
        + (size() == 0 ? "" : ", sequences " + sequences[0] + ".." + sequences[size() - 1]) + "]";
  }

  /**
   * Equal session, step, settledness, sequences and poses (the record default compares arrays by
   * identity).
   */
  @Override
  public boolean equals(Object o) {
    return o instanceof TrajectoryReply t
        && session.equals(t.session)
        && step == t.step
        && settled == t.settled
        && Arrays.equals(sequences, t.sequences)
        && Arrays.equals(poses, t.poses);
  }

  @Override
  public int hashCode() {
    return 31 * (31 * session.hashCode() + Long.hashCode(step)) + Arrays.hashCode(sequences);
  }
}
