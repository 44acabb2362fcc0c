package org.stormslam.core.filter;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertSame;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.util.ArrayList;
import java.util.List;
import org.junit.jupiter.api.Test;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.input.CarmenLogReader;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.Scans;
import org.stormslam.core.testing.TestData;

class OdometryPairingTest {

  private static final double EPS = 1e-9;

  private static OdometryPairing pairing(double offset) {
    return new OdometryPairing(Scans.config(Parameter.odometryTimeOffset, offset));
  }

  /** Straight along x at 0.5 m/s, heading 0.3 rad: a reading every 0.1 s, odometry at t + lag. */
  private static LaserReading straight(int k, double lag) {
    double t = 0.1 * k;
    double s = 0.5 * (t + lag);
    return Scans.odometryOnly(100 + t, new Pose2D(s * Math.cos(0.3), s * Math.sin(0.3), 0.3));
  }

  private static void assertPose(Pose2D expected, Pose2D got) {
    assertEquals(expected.x(), got.x(), EPS, "x");
    assertEquals(expected.y(), got.y(), EPS, "y");
    assertEquals(expected.theta(), got.theta(), EPS, "theta");
  }

  @Test
  void withoutAnOffsetEveryReadingPassesThroughUntouched() {
    OdometryPairing p = new OdometryPairing(SlamConfig.defaults());
    LaserReading r = straight(3, 0);
    assertSame(r, p.pair(r));
    assertEquals(List.of(), p.state(), "nothing kept");
  }

  @Test
  void odometryAheadOfTheScansIsMovedBackToTheScansTime() {
    // measured 0.25 s after each scan: from the fourth reading on, the track at t − 0.25 lies
    // between two readings and a straight drive is undone exactly
    OdometryPairing p = pairing(0.25);
    for (int k = 0; k < 20; k++) {
      LaserReading paired = p.pair(straight(k, 0.25));
      if (k >= 3) {
        assertPose(straight(k, 0).odometry(), paired.odometry());
      } else {
        assertPose(straight(0, 0.25).odometry(), paired.odometry()); // before the track: held
      }
      assertEquals(straight(k, 0).stamp(), paired.stamp(), "the stamp stays");
    }
  }

  @Test
  void odometryBehindTheScansIsCarriedForwardAtThePaceOfTheLastLag() {
    // measured 0.2 s before each scan: once the track is 0.2 s long it is carried forward by
    // 0.2 s exactly on a straight drive; before that the odometry is left as given
    OdometryPairing p = pairing(-0.2);
    for (int k = 0; k < 20; k++) {
      LaserReading given = straight(k, -0.2);
      LaserReading paired = p.pair(given);
      if (k != 2) { // at 0.2 s on the dot it is up to the rounding of the stamps
        assertPose(k > 2 ? straight(k, 0).odometry() : given.odometry(), paired.odometry());
      }
    }
  }

  @Test
  void twoReadingsAMillisecondApartAreNotExtrapolatedAHundredfold() {
    OdometryPairing p = pairing(-0.1);
    p.pair(Scans.odometryOnly(10.000, new Pose2D(0, 0, 0)));
    LaserReading jitter = Scans.odometryOnly(10.001, new Pose2D(0.01, 0, 0.01));
    assertEquals(jitter.odometry(), p.pair(jitter).odometry());
  }

  @Test
  void aTurnStaysATurn() {
    // turning on the spot at 1 rad/s, odometry 0.15 s ahead: the heading at the scan's time
    OdometryPairing p = pairing(0.15);
    Pose2D last = null;
    for (int k = 0; k < 30; k++) {
      double t = 0.1 * k;
      last = p.pair(Scans.odometryOnly(t, new Pose2D(1, 2, Pose2D.normalizeAngle(t + 0.15))))
          .odometry();
    }
    assertPose(new Pose2D(1, 2, Pose2D.normalizeAngle(2.9)), last);
  }

  @Test
  void aRestoredPairingGoesOnExactlyAsTheOriginal() {
    OdometryPairing original = pairing(0.3);
    List<LaserReading> log = new ArrayList<>();
    for (int k = 0; k < 40; k++) {
      // a wavy path with uneven stamps
      double t = 0.07 * k + 0.05 * (k % 3);
      log.add(Scans.odometryOnly(t, new Pose2D(Math.sin(t), t, Math.cos(2 * t))));
    }
    for (int k = 0; k < 20; k++) {
      original.pair(log.get(k));
    }
    OdometryPairing restored = OdometryPairing.restore(
        Scans.config(Parameter.odometryTimeOffset, 0.3), original.state());
    OdometryPairing copy = original.copy();
    for (int k = 20; k < 40; k++) {
      Pose2D expected = original.pair(log.get(k)).odometry();
      assertEquals(expected, restored.pair(log.get(k)).odometry(), "restored, reading " + k);
      assertEquals(expected, copy.pair(log.get(k)).odometry(), "copied, reading " + k);
    }
  }

  @Test
  void whatItKeepsIsBoundedWhateverTheScanRate() {
    // scans arriving all at once (the same stamp) must not grow the state without bound
    OdometryPairing p = pairing(1.0);
    for (int k = 0; k < 3 * OdometryPairing.MAX_KEPT; k++) {
      p.pair(Scans.odometryOnly(5.0, new Pose2D(0.001 * k, 0, 0)));
    }
    assertEquals(OdometryPairing.MAX_KEPT, p.state().size());
    // at a steady 10 Hz only the last second and the reading before it are kept
    OdometryPairing steady = pairing(1.0);
    for (int k = 0; k < 200; k++) {
      steady.pair(straight(k, 1.0));
    }
    assertTrue(steady.state().size() <= 12, "kept " + steady.state().size());
  }

  @Test
  void onTheAcesExcerptWithOdometry100MillisecondsAheadItTakesBackMostOfTheError()
      throws IOException {
    // testdata/degraded/aces_300_offset100.clf is `./stormslam degrade data/aces_300.clf …
    // --time-offset 0.1`: each scan has the odometry of 0.1 s after it, interpolated between
    // readings; paired back, the mean error against the clean log's odometry drops to a fourth
    List<LaserReading> clean = CarmenLogReader.read(TestData.shipped("aces_300.clf"));
    List<LaserReading> ahead = CarmenLogReader.read(
        TestData.repoRoot().resolve("testdata/degraded/aces_300_offset100.clf"));
    OdometryPairing p = pairing(0.1);
    double[] given = new double[2];
    double[] paired = new double[2];
    for (int k = 0; k < clean.size(); k++) {
      Pose2D truth = clean.get(k).odometry();
      addError(given, truth, ahead.get(k).odometry());
      addError(paired, truth, p.pair(ahead.get(k)).odometry());
    }
    assertTrue(paired[0] < 0.3 * given[0], "position: " + paired[0] + " against " + given[0]);
    assertTrue(paired[1] < 0.3 * given[1], "heading: " + paired[1] + " against " + given[1]);
  }

  /** Adds the position and heading errors of {@code got} to {@code sums}. */
  private static void addError(double[] sums, Pose2D truth, Pose2D got) {
    sums[0] += Math.hypot(got.x() - truth.x(), got.y() - truth.y());
    sums[1] += Math.abs(Pose2D.normalizeAngle(got.theta() - truth.theta()));
  }
}
