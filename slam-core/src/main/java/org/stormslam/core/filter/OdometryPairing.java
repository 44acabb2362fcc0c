package org.stormslam.core.filter;

import java.util.ArrayDeque;
import java.util.ArrayList;
import java.util.Iterator;
import java.util.List;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.sensor.LaserReading;

/**
 * Moves each reading's odometry to the scan's own time when the odometry and laser clocks
 * disagree by a known offset ({@code odometryTimeOffset}, seconds: the odometry given with a
 * scan was measured that long after it; negative: before). Sees every reading, in order, before
 * the {@link UpdateGate} (in the topology: the DispatcherBolt), so that the filter, the gate and
 * the trajectory all see the moved odometry.
 *
 * <p>The odometry as given is a track of poses at the readings' stamps; the pose at the scan's
 * time {@code t} is that track at {@code t − offset}. For a positive offset that lies in the
 * past: it is interpolated between the two readings around it (the increment between them
 * scaled, so a turn stays a turn), held at the first reading before the track begins. For a
 * negative one it lies ahead of the newest reading and is extrapolated from the motion of the
 * last {@code |offset|} seconds (the filter answers every scan as it comes; it does not wait for
 * the next), and left as it is until the track is that long. The reference has no such
 * parameter: ROS pairs a scan with the odometry transform at the scan's stamp, so a clock offset
 * there goes uncorrected.
 *
 * <p>Each result depends only on the readings given so far within the last {@code |offset|}
 * seconds and the one before (at most {@link #MAX_KEPT} of them), so a pairing restored from
 * {@link #state()} goes on exactly as the original, and the same raw log paired twice gives the
 * same readings.
 */
public final class OdometryPairing {

  /** Odometry poses kept at most: a bound on the state whatever the scan rate. */
  public static final int MAX_KEPT = 1024;

  private final double offset;
  private final ArrayDeque<StampedPose> track = new ArrayDeque<>();

  public OdometryPairing(SlamConfig config) {
    this.offset = config.odometryTimeOffset();
  }

  /** The odometry poses kept, oldest first: with the configuration, the whole state. */
  public List<StampedPose> state() {
    return new ArrayList<>(track);
  }

  /** A pairing of {@code config} that goes on from {@code state}. */
  public static OdometryPairing restore(SlamConfig config, List<StampedPose> state) {
    OdometryPairing p = new OdometryPairing(config);
    p.track.addAll(state);
    return p;
  }

  /** A pairing in this one's state that goes on independently. */
  public OdometryPairing copy() {
    OdometryPairing c = new OdometryPairing(offset);
    c.track.addAll(track);
    return c;
  }

  private OdometryPairing(double offset) {
    this.offset = offset;
  }

  /** {@code reading} with its odometry at the scan's time; call once per reading, in order. */
  public LaserReading pair(LaserReading reading) {
    if (offset == 0) {
      return reading;
    }
    track.addLast(new StampedPose(reading.stamp(), reading.odometry()));
    double at = reading.stamp() - offset;
    // what no later reading can need: every pose before the last one at or before both the
    // interpolation point and the extrapolation's base
    double horizon = Math.min(at, reading.stamp() - Math.abs(offset));
    while (track.size() > MAX_KEPT || (track.size() > 1 && second().stamp() <= horizon)) {
      track.removeFirst();
    }
    Pose2D pose = offset > 0 ? interpolated(at) : extrapolated(reading, at);
    return new LaserReading(reading.stamp(), pose, reading.laser(), reading.ranges());
  }

  private StampedPose second() {
    Iterator<StampedPose> it = track.iterator();
    it.next();
    return it.next();
  }

  /** The track at {@code at}, which is before the newest pose. */
  private Pose2D interpolated(double at) {
    StampedPose before = null;
    for (StampedPose p : track) {
      if (p.stamp() > at) {
        return before == null ? p.pose() : between(before, p, at);
      }
      before = p;
    }
    return before.pose();
  }

  /**
   * The track carried on past the newest pose to {@code at} at the pace of its last |offset|
   * seconds; the newest pose as it is while the track is shorter than that (at the start, two
   * readings a millisecond apart would carry their jitter a hundred times as far).
   */
  private Pose2D extrapolated(LaserReading newest, double at) {
    StampedPose base = track.getFirst();
    if (base.stamp() > newest.stamp() - Math.abs(offset)) { // as the horizon in pair()
      return newest.odometry();
    }
    return between(base, track.getLast(), at);
  }

  /** The pose at {@code at} on the motion from {@code a} to {@code b}, scaled by time. */
  private static Pose2D between(StampedPose a, StampedPose b, double at) {
    double span = b.stamp() - a.stamp();
    if (span <= 0) {
      return b.pose();
    }
    double f = (at - a.stamp()) / span;
    Pose2D d = b.pose().ominus(a.pose());
    return a.pose().oplus(new Pose2D(f * d.x(), f * d.y(), f * d.theta()));
  }
}
