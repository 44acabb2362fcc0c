package org.stormslam.core.filter;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.Arrays;
import org.junit.jupiter.api.Test;
import org.stormslam.core.random.CounterRng;

/** GMapping's systematic resampling: the general contract, then what only it promises. */
class LowVarianceResamplerTest extends ResamplerContract {

  @Override
  Resampler resampler() {
    return new LowVarianceResampler();
  }

  @Test
  void theOffsetComesFromTheStepsGenerator() {
    double[] w = {0.1, 0.6, 0.3};
    double u = CounterRng.forStep(7, 3).nextDouble();
    assertArrayEquals(LowVarianceResampler.parents(w, u), resampler().parents(w, 7, 3));
  }

  @Test
  void lowVarianceByHand() {
    // pointers at u/3 + k/3 over cumulative 0.5, 0.75, 1
    double[] w = {0.5, 0.25, 0.25};
    assertArrayEquals(new int[] {0, 0, 1}, LowVarianceResampler.parents(w, 0)); // 0, 1/3, 2/3
    assertArrayEquals(new int[] {0, 1, 2}, LowVarianceResampler.parents(w, 0.5)); // 1/6, 1/2, 5/6
    assertArrayEquals(new int[] {0, 1, 2}, LowVarianceResampler.parents(w, 0.99));
    // 0.1, 0.7, 1.0 with pointers 1/6, 1/2, 5/6
    assertArrayEquals(new int[] {1, 1, 2}, LowVarianceResampler.parents(new double[] {0.1, 0.6, 0.3},
        0.5));
    // a pointer exactly on a cumulative boundary goes to the next particle (strict >)
    assertArrayEquals(new int[] {1, 1}, LowVarianceResampler.parents(new double[] {0, 1}, 0));
    assertArrayEquals(new int[] {0, 1}, LowVarianceResampler.parents(new double[] {0.5, 0.5}, 0));
  }

  @Test
  void particlesWithoutWeightAreNeverDrawnEvenByTheRoundingFallback() {
    // the particles of a lost task get weight 0; the last pointer may land past a total that
    // rounding left short, and must then fall on the last particle that has weight
    // (found by search: here the sixth pointer lands at or past the total)
    double[] w = {0.10047321632624884, 0.4074398012118764, 0.0362353821503677,
        0.6588672394716129, 0, 0};
    int[] parents = LowVarianceResampler.parents(w, Math.nextDown(1.0));
    for (int p : parents) {
      assertTrue(p <= 3, "drew particle " + p + " of weight 0: " + Arrays.toString(parents));
    }
    assertEquals(3, parents[5], "the last pointer takes the last particle with weight");
  }

  @Test
  void lowVarianceUsesTheTotalSoUnnormalisedWeightsWork() {
    assertArrayEquals(LowVarianceResampler.parents(new double[] {0.5, 0.25, 0.25}, 0.3),
        LowVarianceResampler.parents(new double[] {2, 1, 1}, 0.3));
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
      int[] parents = LowVarianceResampler.parents(w, u);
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
      assertArrayEquals(new int[] {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, LowVarianceResampler.parents(w, u));
    }
  }

}
