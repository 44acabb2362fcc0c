package org.stormslam.core.matching;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.Random;
import org.junit.jupiter.api.Test;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.map.PatchIds;
import org.stormslam.core.map.PatchedGrid;
import org.stormslam.core.sensor.BeamSet;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.Scans;

class CorrespondencesTest {

  private static final double DELTA = 0.05;
  private static final SlamConfig CONFIG = Scans.config(Parameter.delta, DELTA);

  /** Hits scattered over four patches and their borders. */
  private static PatchedGrid scattered(Random random, int hits) {
    PatchedGrid g = new PatchedGrid(DELTA, -2, -2, 2, 2);
    PatchIds ids = new PatchIds(0);
    for (int k = 0; k < hits; k++) {
      addHit(g, -1.6 + 3.2 * random.nextDouble(), -1.6 + 3.2 * random.nextDouble(), ids);
    }
    return g;
  }

  private static void addHit(PatchedGrid g, double x, double y, PatchIds ids) {
    g.addHit(g.cellOf(x), g.cellOf(y), x, y, ids);
  }

  private static BeamSet beams(int n) {
    float[] ranges = new float[n];
    java.util.Arrays.fill(ranges, 1f);
    return new BeamSet(
        new LaserReading(0, Pose2D.ZERO, Scans.laser(n, -1, 2.0 / n), ranges), CONFIG);
  }

  /** What the map says, looked up afresh: the smallest squared distance to a candidate. */
  private static double fromTheMap(PatchedGrid g, double px, double py, int kernel) {
    double[] out = new double[4 * (2 * kernel + 1) * (2 * kernel + 1)];
    int n = g.occupiedNeighbours(g.cellOf(px), g.cellOf(py), kernel, out, 0);
    double best = Correspondences.NONE;
    for (int k = 0; k < n; k++) {
      double mx = px - out[4 * k] - out[4 * k + 1];
      double my = py - out[4 * k + 2] - out[4 * k + 3];
      best = Math.min(best, mx * mx + my * my);
    }
    return best;
  }

  private static void assertSameBits(double expected, double actual, String where) {
    assertEquals(Double.doubleToRawLongBits(expected), Double.doubleToRawLongBits(actual), where);
  }

  @Test
  void rememberedWindowsGiveWhatTheMapGivesBitForBit() {
    Random random = new Random(3);
    PatchedGrid g = scattered(random, 3000);
    BeamSet beams = beams(6);
    for (int kernel = 0; kernel <= 2; kernel++) {
      Correspondences c = new Correspondences(kernel);
      c.use(g, beams);
      int found = 0;
      // each beam wanders around its own point, as under the hill climber: the same cells
      // again and again (remembered), now and then a new one (looked up, an old one forgotten)
      double[] x = new double[6];
      double[] y = new double[6];
      for (int b = 0; b < 6; b++) {
        x[b] = -1.7 + 3.4 * random.nextDouble();
        y[b] = -1.7 + 3.4 * random.nextDouble();
      }
      for (int k = 0; k < 30000; k++) {
        int b = k % 6;
        double px = x[b] + (random.nextInt(7) - 3) * 0.6 * DELTA;
        double py = y[b] + (random.nextInt(7) - 3) * 0.6 * DELTA;
        double d2 = c.squaredDistance(b, px, py);
        assertSameBits(fromTheMap(g, px, py, kernel), d2,
            "beam " + b + " at (" + px + ", " + py + "), kernel " + kernel);
        found += d2 != Correspondences.NONE ? 1 : 0;
      }
      assertTrue(found > 3000, found + " lookups found a candidate");
    }
  }

  @Test
  void aWriteToTheGridIsSeenAtTheNextUse() {
    PatchedGrid g = new PatchedGrid(DELTA, -2, -2, 2, 2);
    BeamSet beams = beams(1);
    Correspondences c = new Correspondences(1);
    c.use(g, beams);
    assertEquals(Correspondences.NONE, c.squaredDistance(0, 0.51, 0.52), "an empty map");
    addHit(g, 0.5, 0.5, new PatchIds(0));
    c.use(g, beams);
    assertSameBits(fromTheMap(g, 0.51, 0.52, 1), c.squaredDistance(0, 0.51, 0.52),
        "the new hit, not the remembered empty window");
    assertTrue(c.squaredDistance(0, 0.51, 0.52) < 1e-3);
  }

  @Test
  void anotherGridOrAnotherReadingForgetsEveryWindow() {
    Random random = new Random(8);
    PatchedGrid first = scattered(random, 3000);
    PatchedGrid second = scattered(random, 3000);
    BeamSet beams = beams(3);
    Correspondences c = new Correspondences(1);
    int differ = 0;
    for (int round = 0; round < 200; round++) {
      PatchedGrid g = round % 2 == 0 ? first : second;
      BeamSet bs = round % 3 == 0 ? beams(3) : beams;
      c.use(g, bs);
      for (int b = 0; b < 3; b++) {
        double px = -1 + 0.01 * b;
        double py = 0.3 + 0.001 * round;
        assertSameBits(fromTheMap(g, px, py, 1), c.squaredDistance(b, px, py),
            "round " + round + ", beam " + b);
        differ += fromTheMap(first, px, py, 1) != fromTheMap(second, px, py, 1) ? 1 : 0;
      }
    }
    assertTrue(differ > 100, "the two maps answer differently at " + differ + " points");
  }
}
