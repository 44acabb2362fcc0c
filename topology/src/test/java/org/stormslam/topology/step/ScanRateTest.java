package org.stormslam.topology.step;

import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import org.junit.jupiter.api.Test;

class ScanRateTest {

  private static final long SECOND = 1_000_000_000L;

  @Test
  void aSessionBelowTheLimitIsNeverRefused() {
    ScanRate rate = new ScanRate(100);
    for (int k = 0; k < 10_000; k++) {
      assertTrue(rate.admit(k * SECOND / 99), "scan " + k + " at 99 a second");
    }
  }

  @Test
  void aBurstOfASecondsWorthPassesAndTheNextScanIsRefusedUntilTheBucketRefills() {
    ScanRate rate = new ScanRate(100);
    long t = 5 * SECOND;
    for (int k = 0; k < 100; k++) {
      assertTrue(rate.admit(t), "scan " + k + " of the burst");
    }
    assertFalse(rate.admit(t), "the 101st at the same instant");
    assertFalse(rate.admit(t + SECOND / 200), "half a scan's worth later");
    assertTrue(rate.admit(t + SECOND / 100), "a scan's worth later");
    for (int k = 0; k < 100; k++) {
      assertTrue(rate.admit(t + 3 * SECOND), "a second later the bucket is full again: " + k);
    }
    assertFalse(rate.admit(t + 3 * SECOND), "but holds no more than a second's worth");
  }

  @Test
  void aLimitBelowOneScanASecondIsRefused() {
    assertThrows(IllegalArgumentException.class, () -> new ScanRate(0.5));
    assertThrows(IllegalArgumentException.class, () -> new ScanRate(Double.NaN));
  }
}
