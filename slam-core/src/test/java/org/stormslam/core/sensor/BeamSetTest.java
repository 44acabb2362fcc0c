package org.stormslam.core.sensor;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertTrue;

import org.junit.jupiter.api.Test;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.testing.Scans;

/**
 * One reading with a beam of every class. Laser: rangeMin 0.0625, rangeMax 10, beams at
 * −π/2 + i·π/20 (beam 10 straight ahead), mounted at (0.1, 0.2) turned by +π/2 (so beam 10
 * points along the robot's +y). Config: maxRange 8, maxUrange 5, delta 0.05.
 */
class BeamSetTest {

  private static final double EPS = 1e-12;
  private static final double INC = Math.PI / 20;
  private static final Pose2D MOUNT = new Pose2D(0.1, 0.2, Math.PI / 2);
  private static final LaserParams LASER =
      new LaserParams(15, -Math.PI / 2, INC, 0.0625, 10, MOUNT);

  private static final float[] RANGES = {
    Float.NaN, // 0 ignored
    0f, // 1 ignored
    -1f, // 2 ignored
    Float.NEGATIVE_INFINITY, // 3 ignored
    0.01f, // 4 below rangeMin: ignored
    10f, // 5 at rangeMax: no return, traced to maxUrange
    Float.POSITIVE_INFINITY, // 6 no return, traced to maxUrange
    12f, // 7 above rangeMax: no return, traced to maxUrange
    9f, // 8 between maxRange and rangeMax: ignored
    6f, // 9 between maxUrange and maxRange: traced to maxUrange, no hit
    3f, // 10 hit
    4f, // 11 hit
    5f, // 12 exactly maxUrange: hit
    8f, // 13 exactly maxRange: traced to maxUrange, no hit
    0.0625f, // 14 exactly rangeMin: hit
  };

  private static final int[] TRACED = {5, 6, 7, 9, 10, 11, 12, 13, 14};
  private static final int[] HITS = {10, 11, 12, 14};

  private static SlamConfig config(int lskip) {
    return Scans.config(Parameter.maxRange, 8, Parameter.maxUrange, 5, Parameter.lskip, lskip);
  }

  private static BeamSet beams(int lskip) {
    return new BeamSet(new LaserReading(0, Pose2D.ZERO, LASER, RANGES), config(lskip));
  }

  /** Robot-frame point at distance r along beam i. */
  private static double[] along(int i, double r) {
    double a = MOUNT.theta() + LASER.beamAngle(i);
    return new double[] {MOUNT.x() + r * Math.cos(a), MOUNT.y() + r * Math.sin(a)};
  }

  @Test
  void beamsAreClassifiedAsDocumented() {
    BeamSet b = beams(0);
    assertEquals(TRACED.length, b.tracedBeams());
    assertEquals(HITS.length, b.matchedBeams());
    for (int k = 0; k < TRACED.length; k++) {
      int i = TRACED[k];
      boolean hit = java.util.Arrays.stream(HITS).anyMatch(h -> h == i);
      assertEquals(hit, b.endIsHit(k), "beam " + i);
      double[] e = along(i, hit ? RANGES[i] : 5);
      assertEquals(e[0], b.endX(k), EPS, "end x of beam " + i);
      assertEquals(e[1], b.endY(k), EPS, "end y of beam " + i);
    }
  }

  @Test
  void endpointsByHandForTheMountingOffsetAndRotation() {
    BeamSet b = beams(0);
    // beam 10: straight ahead of the laser, which looks along the robot's +y
    assertEquals(0.1, b.endX(4), EPS);
    assertEquals(3.2, b.endY(4), EPS);
    // beam 5: −π/4 in the laser, +π/4 in the robot frame, cut at 5 m
    assertEquals(0.1 + 5 * Math.sqrt(0.5), b.endX(0), EPS);
    assertEquals(0.2 + 5 * Math.sqrt(0.5), b.endY(0), EPS);
    assertFalse(b.endIsHit(0));
    // matched beam 0 is beam 10
    assertEquals(0.1, b.hitX(0), EPS);
    assertEquals(3.2, b.hitY(0), EPS);
    assertEquals(0.1, b.originX());
    assertEquals(0.2, b.originY());
  }

  @Test
  void matchedBeamsCarryTheirHitPoints() {
    BeamSet b = beams(0);
    for (int m = 0; m < HITS.length; m++) {
      int i = HITS[m];
      double[] h = along(i, RANGES[i]);
      assertEquals(h[0], b.hitX(m), EPS);
      assertEquals(h[1], b.hitY(m), EPS);
    }
  }

  @Test
  void lskipMatchesEveryNthBeamByIndexButTracesAll() {
    // lskip 1: beams with odd index; of the hits only 11
    BeamSet one = beams(1);
    assertEquals(TRACED.length, one.tracedBeams());
    assertEquals(1, one.matchedBeams());
    assertEquals(along(11, 4)[0], one.hitX(0), EPS);
    assertEquals(along(11, 4)[1], one.hitY(0), EPS);
    // lskip 2: index ≡ 2 (mod 3): hits 11 and 14
    BeamSet two = beams(2);
    assertEquals(2, two.matchedBeams());
    assertEquals(along(11, 4)[1], two.hitY(0), EPS);
    assertEquals(along(14, 0.0625)[1], two.hitY(1), EPS);
    // lskip 3: index ≡ 3 (mod 4): 11 only (12 is a hit but ≡ 0)
    assertEquals(1, beams(3).matchedBeams());
  }

  @Test
  void withoutMaxRangeConfiguredTheRosDefaultsApply() {
    // maxRange = rangeMax − 0.01 = 9.99, maxUrange = maxRange: beam 8 (9 m) and 9 (6 m) hit,
    // 13 (8 m) hits; 5, 6, 7 are no returns traced to 9.99
    BeamSet b = new BeamSet(new LaserReading(0, Pose2D.ZERO, LASER, RANGES), SlamConfig.defaults());
    assertEquals(10, b.tracedBeams());
    assertEquals(7, b.matchedBeams());
    assertFalse(b.endIsHit(0));
    assertEquals(along(5, 9.99)[0], b.endX(0), EPS);
    assertTrue(b.endIsHit(3), "beam 8 is a hit now");
  }
}
