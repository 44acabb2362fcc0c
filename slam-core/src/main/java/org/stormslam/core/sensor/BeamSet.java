package org.stormslam.core.sensor;

import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;

/**
 * One reading prepared for the filter, computed once and shared by every particle: each beam
 * classified, and the points the matcher and the map update need expressed in the robot frame
 * (so a particle only rotates and translates them).
 *
 * <p>Beam classes, and where we deliberately differ from the reference:
 * <ul>
 *   <li>NaN, zero, negative, -inf, or below the laser's rangeMin: ignored.
 *   <li>At or above the laser's rangeMax, or +inf: "no return" (REP 117). The reference drops
 *       these (they exceed maxRange = rangeMax − 1 cm), so max-range beams clear no free space;
 *       we trace them as free up to maxUrange, without a hit and without scoring them.
 *   <li>Above maxRange (but a return): ignored, as in the reference.
 *   <li>Above maxUrange: traced free up to maxUrange, no hit, not scored (reference).
 *   <li>Otherwise a hit: matched and scored (every (lskip+1)-th), traced, endpoint registered.
 * </ul>
 */
public final class BeamSet {

  /** Matched beams (every (lskip+1)-th hit beam): endpoint, robot frame. */
  final double[] hitX;
  final double[] hitY;
  final int matched;

  /** Traced beams: end point (robot frame) and whether it is a hit. */
  final double[] endX;
  final double[] endY;
  final boolean[] endIsHit;
  final int traced;

  /** Laser origin in the robot frame. */
  final double originX;
  final double originY;

  public BeamSet(LaserReading reading, SlamConfig config) {
    LaserParams laser = reading.laser();
    float[] ranges = reading.ranges();
    int n = ranges.length;
    double maxRange = config.maxRange(laser.rangeMax());
    double maxUrange = config.maxUrange(laser.rangeMax());
    int stride = config.lskip() + 1;
    Pose2D m = laser.mounting();
    double mc = Math.cos(m.theta());
    double ms = Math.sin(m.theta());
    originX = m.x();
    originY = m.y();
    double[] hx = new double[n];
    double[] hy = new double[n];
    double[] ex = new double[n];
    double[] ey = new double[n];
    boolean[] eh = new boolean[n];
    int nm = 0;
    int nt = 0;
    for (int i = 0; i < n; i++) {
      double r = ranges[i];
      double traceTo;
      boolean hit;
      if (!(r > 0) || r < laser.rangeMin()) {
        continue;
      } else if (r >= laser.rangeMax()) {
        traceTo = maxUrange;
        hit = false;
      } else if (r > maxRange) {
        continue;
      } else if (r > maxUrange) {
        traceTo = maxUrange;
        hit = false;
      } else {
        traceTo = r;
        hit = true;
      }
      double a = laser.beamAngle(i);
      double ca = Math.cos(a);
      double sa = Math.sin(a);
      // beam direction in the robot frame
      double dx = mc * ca - ms * sa;
      double dy = ms * ca + mc * sa;
      ex[nt] = originX + traceTo * dx;
      ey[nt] = originY + traceTo * dy;
      eh[nt] = hit;
      nt++;
      if (hit && i % stride == stride - 1) {
        hx[nm] = originX + r * dx;
        hy[nm] = originY + r * dy;
        nm++;
      }
    }
    this.hitX = hx;
    this.hitY = hy;
    this.matched = nm;
    this.endX = ex;
    this.endY = ey;
    this.endIsHit = eh;
    this.traced = nt;
  }

  /** Beams the matcher scores. */
  public int matchedBeams() {
    return matched;
  }

  /** Beams the map update traces. */
  public int tracedBeams() {
    return traced;
  }

  public double hitX(int b) {
    return hitX[b];
  }

  public double hitY(int b) {
    return hitY[b];
  }

  public double endX(int b) {
    return endX[b];
  }

  public double endY(int b) {
    return endY[b];
  }

  public boolean endIsHit(int b) {
    return endIsHit[b];
  }

  public double originX() {
    return originX;
  }

  public double originY() {
    return originY;
  }
}
