package org.stormslam.core.filter;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.Arrays;
import org.junit.jupiter.api.Test;
import org.stormslam.core.random.CounterRng;

class ResamplingTest {

  @Test
  void withOgainTimesNEqualToOneNormalizeIsTheSoftmax() {
    // ogain·N = (1/3)·3 = 1: w ∝ exp(logw) = 1/4, 1/2, 1 → 1/7, 2/7, 4/7
    double[] w = Resampling.normalize(new double[] {0, Math.log(2), Math.log(4)}, 1.0 / 3);
    assertArrayEquals(new double[] {1.0 / 7, 2.0 / 7, 4.0 / 7}, w, 1e-15);
  }

  @Test
  void ogainTimesNFlattensTheWeights() {
    // ogain 3, N 2: w ∝ exp(logw / 6): logw 0, −6 → 1, 1/e
    double[] w = Resampling.normalize(new double[] {0, -6}, 3);
    double e = Math.exp(-1);
    assertArrayEquals(new double[] {1 / (1 + e), e / (1 + e)}, w, 1e-15);
  }

  @Test
  void normalizeIsShiftInvariantAndSafeForHugeLogWeights() {
    double[] a = Resampling.normalize(new double[] {-1, -2, -3, -4}, 3);
    double[] b = Resampling.normalize(new double[] {-1e6 - 1, -1e6 - 2, -1e6 - 3, -1e6 - 4}, 3);
    assertArrayEquals(a, b, 1e-12);
    double[] far = Resampling.normalize(new double[] {-1e9, 0, -1e9}, 1);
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
        Resampling.normalize(new double[] {-7, -7, -7, -7}, 3), 0);
  }

  @Test
  void effectiveSampleSize() {
    assertEquals(4, Resampling.neff(new double[] {0.25, 0.25, 0.25, 0.25}), 1e-12);
    assertEquals(1, Resampling.neff(new double[] {0, 1, 0, 0}), 0);
    assertEquals(2, Resampling.neff(new double[] {0.5, 0, 0.5, 0}), 1e-12);
    // 1 / (0.64 + 4 · 0.0025)
    assertEquals(1 / 0.65, Resampling.neff(new double[] {0.8, 0.05, 0.05, 0.05, 0.05}), 1e-12);
  }

  @Test
  void lowVarianceByHand() {
    // pointers at u/3 + k/3 over cumulative 0.5, 0.75, 1
    double[] w = {0.5, 0.25, 0.25};
    assertArrayEquals(new int[] {0, 0, 1}, Resampling.lowVariance(w, 0)); // 0, 1/3, 2/3
    assertArrayEquals(new int[] {0, 1, 2}, Resampling.lowVariance(w, 0.5)); // 1/6, 1/2, 5/6
    assertArrayEquals(new int[] {0, 1, 2}, Resampling.lowVariance(w, 0.99));
    // 0.1, 0.7, 1.0 with pointers 1/6, 1/2, 5/6
    assertArrayEquals(new int[] {1, 1, 2}, Resampling.lowVariance(new double[] {0.1, 0.6, 0.3},
        0.5));
    // a pointer exactly on a cumulative boundary goes to the next particle (strict >)
    assertArrayEquals(new int[] {1, 1}, Resampling.lowVariance(new double[] {0, 1}, 0));
    assertArrayEquals(new int[] {0, 1}, Resampling.lowVariance(new double[] {0.5, 0.5}, 0));
  }

  @Test
  void particlesWithoutWeightAreNeverDrawnEvenByTheRoundingFallback() {
    // the particles of a lost task get weight 0; the last pointer may land past a total that
    // rounding left short, and must then fall on the last particle that has weight
    // (found by search: here the sixth pointer lands at or past the total)
    double[] w = {0.10047321632624884, 0.4074398012118764, 0.0362353821503677,
        0.6588672394716129, 0, 0};
    int[] parents = Resampling.lowVariance(w, Math.nextDown(1.0));
    for (int p : parents) {
      assertTrue(p <= 3, "drew particle " + p + " of weight 0: " + Arrays.toString(parents));
    }
    assertEquals(3, parents[5], "the last pointer takes the last particle with weight");
  }

  @Test
  void lowVarianceUsesTheTotalSoUnnormalisedWeightsWork() {
    assertArrayEquals(Resampling.lowVariance(new double[] {0.5, 0.25, 0.25}, 0.3),
        Resampling.lowVariance(new double[] {2, 1, 1}, 0.3));
  }

  @Test
  void lowVarianceGivesEachParticleFloorOrCeilingOfNTimesItsWeight() {
    int n = 1000;
    double[] w = new double[n];
    double total = 0;
    for (int i = 0; i < n; i++) {
      w[i] = (i % 7 == 0) ? 0 : 1 + (i % 13) + (i % 5) * 0.37;
      total += w[i];
    }
    for (int i = 0; i < n; i++) {
      w[i] /= total;
    }
    for (int trial = 0; trial < 20; trial++) {
      double u = CounterRng.forStep(1, trial).nextDouble();
      int[] parents = Resampling.lowVariance(w, u);
      assertEquals(n, parents.length);
      int[] copies = new int[n];
      for (int k = 0; k < n; k++) {
        copies[parents[k]]++;
        if (k > 0) {
          assertTrue(parents[k - 1] <= parents[k], "parents ascend");
        }
      }
      for (int i = 0; i < n; i++) {
        assertTrue(Math.abs(copies[i] - n * w[i]) < 1 + 1e-9,
            "particle " + i + ": " + copies[i] + " copies for N·w = " + n * w[i]);
        if (w[i] == 0) {
          assertEquals(0, copies[i], "zero weight, no copies");
        }
      }
    }
  }

  @Test
  void uniformWeightsKeepEveryParticleOnce() {
    double[] w = new double[10];
    java.util.Arrays.fill(w, 0.1);
    // (not u = 0: pointers then sit exactly on the cumulative sums, where rounding decides)
    for (double u : new double[] {0.001, 0.25, 0.5, 0.999}) {
      assertArrayEquals(new int[] {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, Resampling.lowVariance(w, u));
    }
  }

  @Test
  void bestIsTheLargestWeightSumAndTheLowestIndexOnTies() {
    assertEquals(2, Resampling.best(new double[] {-5, -3, -1, -2}));
    assertEquals(1, Resampling.best(new double[] {1, 3, 3, 2}));
    assertEquals(0, Resampling.best(new double[] {-4, -4, -4}));
    assertEquals(0, Resampling.best(new double[] {7}));
  }
}
