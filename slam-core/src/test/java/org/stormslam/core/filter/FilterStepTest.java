package org.stormslam.core.filter;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertNull;
import static org.junit.jupiter.api.Assertions.assertTrue;

import org.junit.jupiter.api.Test;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;

class FilterStepTest {

  private static SlamConfig config(int n) {
    return SlamConfig.defaults().with(Parameter.particles, n);
  }

  private static ParticleValue value(int i, double logWeight, double weightSum, double x) {
    return new ParticleValue(i, new Pose2D(x, 0, 0), logWeight, weightSum, null);
  }

  @Test
  void equalWeightsKeepTheParticlesAndAnswerTheBestWeightSum() {
    FilterStep f = new FilterStep(config(3));
    FilterStep.Decision d = f.decide(5, new ParticleValue[] {
        value(0, -1, -10, 1), value(1, -1, -4, 2), value(2, -1, -7, 3)}, false);
    assertFalse(d.resampled());
    assertNull(d.parents());
    assertEquals(3, d.neff(), 1e-12);
    assertEquals(1, d.best());
    assertEquals(new Pose2D(2, 0, 0), d.bestPose());
    assertEquals(1, d.bestDescendant());
    assertEquals(2, d.estimate().mean().x(), 1e-12);
  }

  @Test
  void resamplesWhenNeffFallsBelowTheThresholdButNeverOnTheFirstStep() {
    SlamConfig c = config(4);
    FilterStep f = new FilterStep(c);
    // ogain·N = 12: a log-weight gap of 120 leaves one particle with all the weight
    ParticleValue[] skewed = {value(0, -120, -1, 0), value(1, 0, -2, 0),
        value(2, -120, -3, 0), value(3, -120, -4, 0)};
    assertFalse(f.decide(0, skewed, false).resampled(), "step 0 never resamples");
    FilterStep.Decision d = f.decide(1, skewed, false);
    assertTrue(d.neff() < c.resampleThreshold() * 4);
    assertArrayEquals(new int[] {1, 1, 1, 1}, d.parents());
    assertEquals(0, d.best(), "the best is by weightSum, not by this step's weight");
    assertEquals(0, d.bestDescendant(), "new particle 0 descends from 1, the best drawn");
  }

  @Test
  void theParentsAreTheResamplersOwnDraw() {
    SlamConfig c = config(4);
    ParticleValue[] v = {value(0, -20, 0, 0), value(1, 0, 0, 0), value(2, -5, 0, 0),
        value(3, -60, 0, 0)};
    FilterStep.Decision d = new FilterStep(c).decide(9, v, true);
    assertArrayEquals(new LowVarianceResampler().parents(d.weights(), c.seed(), 9), d.parents());
    Resampler allToLast = (w, seed, step) -> new int[] {3, 3, 3, 3};
    assertArrayEquals(new int[] {3, 3, 3, 3},
        new FilterStep(c, allToLast).decide(9, v, true).parents());
  }

  @Test
  void aLostParticleHasNoWeightIsNeverDrawnNorTheBest() {
    FilterStep f = new FilterStep(config(3));
    FilterStep.Decision d = f.decide(3, new ParticleValue[] {
        null, value(1, -1, -50, 4), value(2, -1, -60, 6)}, true);
    assertEquals(0, d.weights()[0]);
    assertTrue(d.resampled(), "forced");
    for (int p : d.parents()) {
      assertTrue(p > 0, "a lost particle was drawn");
    }
    assertEquals(1, d.best());
    assertEquals(5, d.estimate().mean().x(), 1e-12, "the estimate ignores the lost particle");
  }
}
