package org.stormslam.core.filter;

/**
 * What one processed reading cost and did: one row of {@code timings.csv}.
 *
 * @param readingIndex index of the reading in the input (0-based, counting skipped ones)
 * @param scoreEvaluations score() calls of all particles in this step
 * @param neff effective sample size before resampling
 */
public record StepReport(
    int readingIndex,
    double stamp,
    double totalMs,
    long scoreEvaluations,
    double scanMatchMs,
    double mapUpdateMs,
    double resampleMs,
    boolean resampled,
    double neff) {}
