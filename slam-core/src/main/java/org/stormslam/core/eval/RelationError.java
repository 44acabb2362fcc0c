package org.stormslam.core.eval;

import org.stormslam.core.geometry.Pose2D;

/**
 * How far one relation is off: the trajectory's poses at its two stamps and the translational
 * (m) and rotational (deg) parts of {@code (pose(t2) ⊖ pose(t1)) ⊖ relation}.
 */
public record RelationError(
    Relation relation, Pose2D from, Pose2D to, double translation, double rotationDeg) {}
