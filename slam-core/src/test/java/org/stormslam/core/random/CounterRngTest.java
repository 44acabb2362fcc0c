package org.stormslam.core.random;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.Arrays;
import org.junit.jupiter.api.Test;

class CounterRngTest {

  private static long[] first(CounterRng r, int n) {
    long[] out = new long[n];
    for (int i = 0; i < n; i++) {
      out[i] = r.nextLong();
    }
    return out;
  }

  @Test
  void theSequenceIsAPureFunctionOfTheKey() {
    assertArrayEquals(first(new CounterRng(42, 7, 3), 100), first(new CounterRng(42, 7, 3), 100));
    assertArrayEquals(first(CounterRng.forStep(42, 7), 10), first(new CounterRng(42, 7, -1), 10));
  }

  @Test
  void changingAnyPartOfTheKeyChangesTheSequence() {
    long[] base = first(new CounterRng(42, 7, 3), 16);
    long[][] others = {
      first(new CounterRng(43, 7, 3), 16),
      first(new CounterRng(42, 8, 3), 16),
      first(new CounterRng(42, 7, 4), 16),
      first(new CounterRng(42, 3, 7), 16), // step and index are not interchangeable
      first(CounterRng.forStep(42, 7), 16),
    };
    for (long[] o : others) {
      assertFalse(Arrays.equals(base, o));
      for (int i = 0; i < 16; i++) {
        assertTrue(base[i] != o[i], "draw " + i + " coincides");
      }
    }
  }

  @Test
  void neighbouringIndicesGiveDistinctFirstDraws() {
    java.util.Set<Long> seen = new java.util.HashSet<>();
    for (long step = 0; step < 50; step++) {
      for (long index = 0; index < 200; index++) {
        assertTrue(seen.add(new CounterRng(42, step, index).nextLong()),
            "collision at step " + step + " index " + index);
      }
    }
  }

  @Test
  void nextDoubleIsInTheUnitIntervalWithMeanOneHalf() {
    CounterRng r = new CounterRng(1, 2, 3);
    int n = 200_000;
    double sum = 0;
    for (int i = 0; i < n; i++) {
      double u = r.nextDouble();
      assertTrue(u >= 0 && u < 1, "draw " + u);
      sum += u;
    }
    // uniform: variance 1/12; 5 standard errors
    assertEquals(0.5, sum / n, 5 * Math.sqrt(1.0 / 12 / n));
  }

  @Test
  void gaussianHasUnitVarianceAndZeroMean() {
    CounterRng r = new CounterRng(9, 0, 0);
    int n = 200_000;
    double sum = 0;
    double sumSq = 0;
    double sum4 = 0;
    for (int i = 0; i < n; i++) {
      double g = r.nextGaussian();
      assertTrue(Double.isFinite(g));
      sum += g;
      sumSq += g * g;
      sum4 += g * g * g * g;
    }
    // standard errors: of the mean 1/sqrt(n); of the mean square sqrt(Var g²) = sqrt(2/n)
    assertEquals(0, sum / n, 5 / Math.sqrt(n));
    assertEquals(1, sumSq / n, 5 * Math.sqrt(2.0 / n));
    // fourth moment 3 (a normal, not a uniform or a sum of few uniforms); Var g⁴ = 105 − 9
    assertEquals(3, sum4 / n, 5 * Math.sqrt(96.0 / n));
  }

  @Test
  void gaussianScalesBySigma() {
    CounterRng a = new CounterRng(5, 6, 7);
    CounterRng b = new CounterRng(5, 6, 7);
    for (int i = 0; i < 100; i++) {
      assertEquals(0.25 * a.nextGaussian(), b.gaussian(0.25), 0);
    }
  }

  @Test
  void gaussianOfZeroSigmaIsExactlyZero() {
    CounterRng a = new CounterRng(5, 6, 7);
    for (int i = 0; i < 10; i++) {
      assertEquals(0, Double.compare(0.0, a.gaussian(0)), "exactly +0.0");
    }
  }
}
