package org.stormslam.core.eval;

import java.util.Locale;

/**
 * The relations metric of Kümmerle et al. (2009) for one trajectory: mean and sample standard
 * deviation of the translational (m) and rotational (deg) error over the relations whose two
 * stamps both have a pose, and of their squares (m², deg²).
 *
 * @param relations relations in the file
 * @param used relations with a pose at both stamps; the statistics are over these
 * @param missing relations without a pose at one of their stamps ({@code relations - used})
 */
public record RelationsResult(
    int relations,
    int used,
    int missing,
    double transMean,
    double transStd,
    double rotMeanDeg,
    double rotStdDeg,
    double transSqMean,
    double transSqStd,
    double rotSqMean,
    double rotSqStd) {

  /** One line for people, e.g. {@code translation 0.0523 ± 0.0411 m, rotation ...}. */
  public String format() {
    return String.format(Locale.ROOT,
        "translation %.4f ± %.4f m, rotation %.2f ± %.2f deg, over %d relations "
            + "(%d without a pose); squared: translation %.5f ± %.5f m², rotation %.3f ± %.3f deg²",
        transMean, transStd, rotMeanDeg, rotStdDeg, used, missing,
        transSqMean, transSqStd, rotSqMean, rotSqStd);
  }

  @Override
  public String toString() {
    return format();
  }
}
