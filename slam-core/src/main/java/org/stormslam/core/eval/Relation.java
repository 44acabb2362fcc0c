package org.stormslam.core.eval;

import org.stormslam.core.geometry.Pose2D;

/**
 * One ground-truth relation: the true motion of the robot from its pose at {@code t1} to its
 * pose at {@code t2}, expressed in the frame of the first (pose(t2) ⊖ pose(t1)).
 */
public record Relation(double t1, double t2, Pose2D motion) {}
