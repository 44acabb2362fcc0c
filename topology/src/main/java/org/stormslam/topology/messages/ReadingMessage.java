package org.stormslam.topology.messages;

import java.util.Objects;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserReading;

/**
 * Dispatcher → every ScanMatcher task: one reading to process, with the odometry of the
 * previous processed reading (the motion model's start) and the motion noise sigmas.
 */
public record ReadingMessage(
    String session,
    long step,
    int readingIndex,
    LaserReading reading,
    Pose2D previousOdometry,
    Pose2D motionNoise) implements SessionMessage {

  public ReadingMessage {
    MessageChecks.session(session);
    MessageChecks.step(step);
    MessageChecks.nonNegative(readingIndex, "reading index");
    Objects.requireNonNull(reading, "reading");
    Objects.requireNonNull(previousOdometry, "previousOdometry");
    Objects.requireNonNull(motionNoise, "motionNoise");
  }
}
