package org.stormslam.core.eval;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import org.junit.jupiter.api.Test;

class SampleStatsTest {

  @Test
  void meanAndSampleDeviationOfOneToFour() {
    SampleStats s = new SampleStats();
    for (double x : new double[] {1, 2, 3, 4}) {
      s.add(x);
    }
    assertEquals(4, s.count());
    assertEquals(2.5, s.mean(), 1e-15);
    assertEquals(Math.sqrt(5.0 / 3), s.std(), 1e-15, "divides by n - 1 = 3");
  }

  @Test
  void undefinedStatisticsAreNaN() {
    SampleStats s = new SampleStats();
    assertTrue(Double.isNaN(s.mean()));
    s.add(7);
    assertEquals(7, s.mean());
    assertTrue(Double.isNaN(s.std()), "one value has no sample deviation");
  }

  @Test
  void largeOffsetDoesNotSwampASmallSpread() {
    SampleStats s = new SampleStats();
    s.add(1e9 + 1);
    s.add(1e9 + 3);
    assertEquals(Math.sqrt(2), s.std(), 1e-6);
  }
}
