package org.stormslam.core.filter;

import org.stormslam.core.geometry.Pose2D;

/**
 * What a ScanMatcher task reports about one particle after a step: everything the resampler
 * needs, never the map. {@code index} is the particle's global index (0 … N−1).
 */
public record ParticleValue(
    int index, Pose2D pose, double logWeight, double weightSum, TrajectoryNode node) {}
