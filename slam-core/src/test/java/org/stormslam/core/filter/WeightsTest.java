package org.stormslam.core.filter;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;

import org.junit.jupiter.api.Test;

class WeightsTest {

  @Test
  void withOgainTimesNEqualToOneNormalizeIsTheSoftmax() {
    // ogain·N = (1/3)·3 = 1: w ∝ exp(logw) = 1/4, 1/2, 1 → 1/7, 2/7, 4/7
    double[] w = Weights.normalize(new double[] {0, Math.log(2), Math.log(4)}, 1.0 / 3);
    assertArrayEquals(new double[] {1.0 / 7, 2.0 / 7, 4.0 / 7}, w, 1e-15);
  }

  @Test
  void ogainTimesNFlattensTheWeights() {
    // ogain 3, N 2: w ∝ exp(logw / 6): logw 0, −6 → 1, 1/e
    double[] w = Weights.normalize(new double[] {0, -6}, 3);
    double e = Math.exp(-1);
    assertArrayEquals(new double[] {1 / (1 + e), e / (1 + e)}, w, 1e-15);
  }

  @Test
  void normalizeIsShiftInvariantAndSafeForHugeLogWeights() {
    double[] a = Weights.normalize(new double[] {-1, -2, -3, -4}, 3);
    double[] b = Weights.normalize(new double[] {-1e6 - 1, -1e6 - 2, -1e6 - 3, -1e6 - 4}, 3);
    assertArrayEquals(a, b, 1e-12);
    double[] far = Weights.normalize(new double[] {-1e9, 0, -1e9}, 1);
    assertArrayEquals(new double[] {0, 1, 0}, far, 0);
    double sum = 0;
    for (double x : a) {
      sum += x;
    }
    assertEquals(1, sum, 1e-15);
  }

  @Test
  void equalLogWeightsGiveUniformWeights() {
    assertArrayEquals(new double[] {0.25, 0.25, 0.25, 0.25},
        Weights.normalize(new double[] {-7, -7, -7, -7}, 3), 0);
  }

  @Test
  void effectiveSampleSize() {
    assertEquals(4, Weights.neff(new double[] {0.25, 0.25, 0.25, 0.25}), 1e-12);
    assertEquals(1, Weights.neff(new double[] {0, 1, 0, 0}), 0);
    assertEquals(2, Weights.neff(new double[] {0.5, 0, 0.5, 0}), 1e-12);
    // 1 / (0.64 + 4 · 0.0025)
    assertEquals(1 / 0.65, Weights.neff(new double[] {0.8, 0.05, 0.05, 0.05, 0.05}), 1e-12);
  }

  @Test
  void bestIsTheLargestWeightSumAndTheLowestIndexOnTies() {
    assertEquals(2, Weights.best(new double[] {-5, -3, -1, -2}));
    assertEquals(1, Weights.best(new double[] {1, 3, 3, 2}));
    assertEquals(0, Weights.best(new double[] {-4, -4, -4}));
    assertEquals(0, Weights.best(new double[] {7}));
  }
}
