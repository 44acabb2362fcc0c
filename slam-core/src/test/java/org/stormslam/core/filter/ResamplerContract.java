package org.stormslam.core.filter;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.Arrays;
import org.junit.jupiter.api.Test;

/**
 * What every {@link Resampler} must do (its contract): a new strategy gets a test class that
 * extends this one and passes it unchanged.
 */
abstract class ResamplerContract {

  abstract Resampler resampler();

  private static final double[] SKEWED = {0.02, 0.3, 0, 0.05, 0.4, 0.01, 0, 0.12, 0.1, 0};

  @Test
  void givesEachNewParticleAParentInRangeInAscendingOrder() {
    for (long step = 0; step < 50; step++) {
      int[] parents = resampler().parents(SKEWED, 42, step);
      assertEquals(SKEWED.length, parents.length);
      for (int j = 0; j < parents.length; j++) {
        assertTrue(parents[j] >= 0 && parents[j] < SKEWED.length, "parent " + parents[j]);
        assertTrue(j == 0 || parents[j - 1] <= parents[j], "ascending: "
            + Arrays.toString(parents));
      }
    }
  }

  @Test
  void neverDrawsAParticleWithoutWeight() {
    for (long step = 0; step < 200; step++) {
      for (int p : resampler().parents(SKEWED, 1, step)) {
        assertTrue(SKEWED[p] > 0, "drew particle " + p + " of weight 0 at step " + step);
      }
    }
    double[] lostTail = {0.2, 0.5, 0.3, 0, 0, 0};
    for (long step = 0; step < 200; step++) {
      for (int p : resampler().parents(lostTail, 9, step)) {
        assertTrue(p <= 2, "drew a lost task's particle " + p);
      }
    }
  }

  @Test
  void onlyProportionsCount() {
    double[] scaled = Arrays.stream(SKEWED).map(w -> 7.5 * w).toArray();
    for (long step = 0; step < 20; step++) {
      assertArrayEquals(resampler().parents(SKEWED, 3, step),
          resampler().parents(scaled, 3, step));
    }
  }

  @Test
  void aParticleWithAllTheWeightTakesEveryCopy() {
    double[] w = {0, 0, 1, 0};
    assertArrayEquals(new int[] {2, 2, 2, 2}, resampler().parents(w, 5, 11));
  }

  @Test
  void isUnbiasedOverManySteps() {
    int steps = 4000;
    double[] copies = new double[SKEWED.length];
    for (long step = 0; step < steps; step++) {
      for (int p : resampler().parents(SKEWED, 17, step)) {
        copies[p]++;
      }
    }
    for (int i = 0; i < SKEWED.length; i++) {
      double expected = SKEWED.length * SKEWED[i];
      assertEquals(expected, copies[i] / steps, 0.05,
          "mean copies of particle " + i + " (weight " + SKEWED[i] + ")");
    }
  }

  @Test
  void isAPureFunctionOfWeightsSeedAndStep() {
    Resampler a = resampler();
    Resampler b = resampler();
    for (long step = 0; step < 20; step++) {
      int[] first = a.parents(SKEWED, 99, step);
      resampler().parents(SKEWED, 98, step); // other calls in between change nothing
      assertArrayEquals(first, b.parents(SKEWED, 99, step));
    }
    boolean differ = false;
    for (long step = 1; step < 20; step++) {
      differ |= !Arrays.equals(a.parents(SKEWED, 99, 0), a.parents(SKEWED, 99, step));
    }
    assertTrue(differ, "the draw depends on the step");
  }
}
