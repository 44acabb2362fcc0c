package org.stormslam.core.sensor;

import org.stormslam.core.geometry.Pose2D;

/**
 * The geometry of a laser range finder: beam i points at {@code angleMin + i * angleIncrement}
 * in the laser frame, which sits at {@code mounting} in the robot frame. Readings outside
 * [rangeMin, rangeMax] are not returns; a reading at or above rangeMax (or +inf) means "no return
 * within range", which still clears free space (see {@code BeamSet}).
 *
 * <p>Upside-down lasers are expressed with a negative {@code angleIncrement}; the constructor
 * accepts either sign.
 */
public record LaserParams(
    int beamCount,
    double angleMin,
    double angleIncrement,
    double rangeMin,
    double rangeMax,
    Pose2D mounting) {

  /** Largest scan this project accepts (the wire format's bound as well). */
  public static final int MAX_BEAMS = 8192;

  public LaserParams {
    if (beamCount < 1 || beamCount > MAX_BEAMS) {
      throw new IllegalArgumentException(
          "beam count " + beamCount + " outside [1, " + MAX_BEAMS + "]");
    }
    if (!Double.isFinite(angleMin) || !Double.isFinite(angleIncrement) || angleIncrement == 0) {
      throw new IllegalArgumentException(
          "bad beam angles: angleMin=" + angleMin + " angleIncrement=" + angleIncrement);
    }
    if (!(rangeMin >= 0) || !(rangeMax > rangeMin) || !Double.isFinite(rangeMax)) {
      throw new IllegalArgumentException(
          "bad range limits: rangeMin=" + rangeMin + " rangeMax=" + rangeMax);
    }
    if (mounting == null || !mounting.isFinite()) {
      throw new IllegalArgumentException("bad laser mounting: " + mounting);
    }
  }

  public double beamAngle(int i) {
    return angleMin + i * angleIncrement;
  }
}
