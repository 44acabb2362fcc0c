package org.stormslam.core.geometry;

/** A pose at a time (seconds): one row of a trajectory. */
public record StampedPose(double stamp, Pose2D pose) {}
