package org.stormslam.core.filter;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.ArrayList;
import java.util.List;
import org.junit.jupiter.api.Test;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.Scans;

class UpdateGateTest {

  /** Feeds odometry poses at stamps 0, 1, 2, …; returns which were accepted. */
  private static boolean[] feed(UpdateGate gate, Pose2D... odometry) {
    boolean[] out = new boolean[odometry.length];
    for (int k = 0; k < odometry.length; k++) {
      out[k] = gate.accept(Scans.odometryOnly(k, odometry[k]));
    }
    return out;
  }

  private static Pose2D xy(double x, double y) {
    return new Pose2D(x, y, 0);
  }

  private static Pose2D th(double theta) {
    return new Pose2D(0, 0, theta);
  }

  @Test
  void aCopyGoesOnExactlyAsTheOriginalAndIndependentlyOfIt() {
    UpdateGate gate = new UpdateGate(SlamConfig.defaults());
    feed(gate, xy(0, 0), xy(0.4, 0), th(0.3));
    UpdateGate copy = gate.copy();
    assertGoesOnAlike(gate, copy);
  }

  @Test
  void aGateRestoredFromItsStateGoesOnExactlyAsTheOriginal() {
    UpdateGate gate = new UpdateGate(SlamConfig.defaults());
    feed(gate, xy(0, 0), xy(0.4, 0), th(0.3), xy(1.4, 0));
    UpdateGate restored = UpdateGate.restore(SlamConfig.defaults(), gate.state());
    assertEquals(gate.state(), restored.state());
    assertGoesOnAlike(gate, restored);
  }

  private static void assertGoesOnAlike(UpdateGate gate, UpdateGate other) {
    Pose2D[] rest = {xy(0.8, 0), xy(1.3, 0.1), th(0.9), xy(2, 0)};
    boolean[] original = new boolean[rest.length];
    Pose2D[] noises = new Pose2D[rest.length];
    for (int k = 0; k < rest.length; k++) {
      original[k] = gate.accept(Scans.odometryOnly(3 + k, rest[k]));
      noises[k] = gate.motionNoise();
    }
    for (int k = 0; k < rest.length; k++) {
      assertEquals(original[k], other.accept(Scans.odometryOnly(3 + k, rest[k])), "reading " + k);
      assertEquals(noises[k], other.motionNoise(), "noise of reading " + k);
    }
  }

  @Test
  void theFirstReadingIsAcceptedEvenWithoutMotion() {
    UpdateGate gate = new UpdateGate(SlamConfig.defaults());
    assertTrue(gate.accept(Scans.odometryOnly(0, new Pose2D(5, 5, 1))));
    assertEquals(Pose2D.ZERO, gate.motionNoise());
    assertFalse(gate.accept(Scans.odometryOnly(1, new Pose2D(5, 5, 1))));
  }

  @Test
  void linearUpdateCountsPathLengthNotDisplacement() {
    UpdateGate gate = new UpdateGate(SlamConfig.defaults()); // linearUpdate 1.0
    // back and forth: 0.375 m each way, displacement never above 0.375 m; accepted at a path
    // of 1.125 m; then 0.375 + 0.375 + 0.125 = 0.875 m is not enough, and + 0.125 = 1.0 is
    assertArrayEquals(new boolean[] {true, false, false, true, false, false, false, true},
        feed(gate, xy(0, 0), xy(0.375, 0), xy(0, 0), xy(0.375, 0), xy(0, 0), xy(0, 0.375),
            xy(0, 0.5), xy(0, 0.375)));
  }

  @Test
  void theAccumulatedPathResetsWhenAReadingIsAccepted() {
    UpdateGate gate = new UpdateGate(SlamConfig.defaults());
    assertArrayEquals(new boolean[] {true, false, true, false, true},
        feed(gate, xy(0, 0), xy(0.5, 0), xy(1, 0), xy(1.75, 0), xy(2, 0)));
  }

  @Test
  void angularUpdateSumsWrappedTurns() {
    UpdateGate gate = new UpdateGate(SlamConfig.defaults()); // angularUpdate 0.5
    // +0.25, −0.25: net rotation zero, summed 0.5
    assertArrayEquals(new boolean[] {true, false, true}, feed(gate, th(0), th(0.25), th(0)));
    // across ±π: 3.0 → −3.0 is a turn of 2π − 6 ≈ 0.283 rad, not 6
    UpdateGate wrap = new UpdateGate(SlamConfig.defaults());
    assertArrayEquals(new boolean[] {true, false, true},
        feed(wrap, th(3.0), th(-3.0), th(3.0)));
  }

  /**
   * A gate that processed a turn in place from 0 to 0.5 rad (0.125 rad a reading) and was told
   * that the best pose turned {@code matchedTurn} meanwhile.
   */
  private static UpdateGate afterATurnMatched(SlamConfig config, double matchedTurn) {
    UpdateGate gate = new UpdateGate(config);
    feed(gate, th(0));
    gate.matched(th(0));
    assertArrayEquals(new boolean[] {false, false, false, true},
        feed(gate, th(0.125), th(0.25), th(0.375), th(0.5)));
    gate.matched(th(matchedTurn));
    return gate;
  }

  @Test
  void aTurnTheMatchFoundTwiceAsFarIsCountedTwiceAfterwards() {
    // wheels that slip in turns: the odometry reports half; the next turn is processed after
    // 0.25 rad reported, not 0.5
    UpdateGate gate = afterATurnMatched(SlamConfig.defaults(), 1.0);
    assertArrayEquals(new boolean[] {false, true}, feed(gate, th(0.625), th(0.75)));
    UpdateGate reference = afterATurnMatched(Scans.config(Parameter.matchedTurnUpdate, 0), 1.0);
    assertArrayEquals(new boolean[] {false, false, false, true},
        feed(reference, th(0.625), th(0.75), th(0.875), th(1.0)), "matchedTurnUpdate: 0");
  }

  @Test
  void theGainStartsAtOneAndAHalfTimesAndIsAtMostTwice() {
    assertArrayEquals(new boolean[] {false, false, true},
        feed(afterATurnMatched(SlamConfig.defaults(), 0.5 * 1.6), th(0.625), th(0.75),
            th(0.875)), "1.6 times: 0.375 rad count 0.6");
    assertArrayEquals(new boolean[] {false, false, false, true},
        feed(afterATurnMatched(SlamConfig.defaults(), 0.5 * 1.4), th(0.625), th(0.75),
            th(0.875), th(1.0)), "1.4 times is within what clean odometry shows");
    assertArrayEquals(new boolean[] {false, true, false, true},
        feed(afterATurnMatched(SlamConfig.defaults(), 0.5 * 5), th(0.625), th(0.75),
            th(0.875), th(1.0)), "5 times: counted twice");
  }

  @Test
  void onceCountedMoreATurnMatchedAFifthFartherKeepsItAndOneMatchedAsReportedEndsIt() {
    UpdateGate gate = afterATurnMatched(SlamConfig.defaults(), 1.0);
    assertArrayEquals(new boolean[] {false, true}, feed(gate, th(0.625), th(0.75)));
    gate.matched(th(1.0 + 0.25 * 1.4)); // 1.4 times: kept, as 1.4
    assertArrayEquals(new boolean[] {false, false, true},
        feed(gate, th(0.875), th(1.0), th(1.125)), "0.375 rad count 0.525");
    gate.matched(th(1.35 + 0.375)); // as reported: the gain is gone
    assertArrayEquals(new boolean[] {false, false, false, true},
        feed(gate, th(1.25), th(1.375), th(1.5), th(1.625)));
  }

  @Test
  void turnsBackAndForthSetNoGain() {
    // 0.5 rad of small turns with no net rotation (ACES's odometry wobbles so at times): the
    // match's turn says nothing about the odometry's scale in turns
    UpdateGate gate = new UpdateGate(SlamConfig.defaults());
    feed(gate, th(0));
    gate.matched(th(0));
    assertArrayEquals(new boolean[] {false, false, false, true},
        feed(gate, th(0.125), th(0), th(0.125), th(0)));
    gate.matched(th(0.3));
    assertArrayEquals(new boolean[] {false, false, false, true},
        feed(gate, th(0.125), th(0.25), th(0.375), th(0.5)));
  }

  @Test
  void aGateRestoredFromItsStateKeepsTheGain() {
    UpdateGate gate = afterATurnMatched(SlamConfig.defaults(), 1.0);
    UpdateGate restored = UpdateGate.restore(SlamConfig.defaults(), gate.state());
    assertEquals(gate.state(), restored.state());
    assertArrayEquals(new boolean[] {false, true}, feed(restored, th(0.625), th(0.75)));
  }

  @Test
  void temporalUpdateIsOffWhenNegative() {
    UpdateGate gate = new UpdateGate(SlamConfig.defaults()); // temporalUpdate −1
    boolean[] accepted = new boolean[50];
    for (int k = 0; k < accepted.length; k++) {
      accepted[k] = gate.accept(Scans.odometryOnly(k * 100.0, Pose2D.ZERO));
    }
    assertTrue(accepted[0]);
    for (int k = 1; k < accepted.length; k++) {
      assertFalse(accepted[k], "reading " + k);
    }
  }

  @Test
  void temporalUpdateAcceptsReadingsMoreThanThatManySecondsLater() {
    UpdateGate gate = new UpdateGate(Scans.config(Parameter.temporalUpdate, 2));
    // stamps 0 1 2 3 4 5 6: 2 − 0 is not more than 2; 3 is; then 5 − 3 is not, 6 is
    assertArrayEquals(new boolean[] {true, false, false, true, false, false, true},
        feed(gate, th(0), th(0), th(0), th(0), th(0), th(0), th(0)));
    UpdateGate zero = new UpdateGate(Scans.config(Parameter.temporalUpdate, 0));
    assertArrayEquals(new boolean[] {true, true, true}, feed(zero, th(0), th(0), th(0)));
  }

  @Test
  void motionNoiseIsTheRootOfTheSummedPerReadingVariances() {
    // srr .1 srt .2 str .1 stt .2; motions (1, 0, 0) then (0, 0, 0.5):
    // σ = (0.1, 0.03, 0.2) and (0.05, 0.05, 0.1)
    UpdateGate g = new UpdateGate(Scans.config(Parameter.linearUpdate, 1.5));
    assertTrue(g.accept(Scans.odometryOnly(0, Pose2D.ZERO)));
    assertFalse(g.accept(Scans.odometryOnly(1, new Pose2D(1, 0, 0))));
    assertTrue(g.accept(Scans.odometryOnly(2, new Pose2D(1, 0, 0.5))));
    Pose2D s = g.motionNoise();
    assertEquals(Math.sqrt(0.1 * 0.1 + 0.05 * 0.05), s.x(), 1e-15);
    assertEquals(Math.sqrt(0.03 * 0.03 + 0.05 * 0.05), s.y(), 1e-15);
    assertEquals(Math.sqrt(0.2 * 0.2 + 0.1 * 0.1), s.theta(), 1e-15);
    // the sum restarts after an accepted reading: next, one reading of (0, 0, 0.5) alone
    assertTrue(g.accept(Scans.odometryOnly(3, new Pose2D(1, 0, 1.0))));
    assertEquals(0.05, g.motionNoise().x(), 1e-15);
    assertEquals(0.05, g.motionNoise().y(), 1e-15);
    assertEquals(0.1, g.motionNoise().theta(), 1e-15);
  }

  @Test
  void eachReadingsMotionIsInTheFrameOfTheReadingBefore() {
    UpdateGate g = new UpdateGate(Scans.config(Parameter.linearUpdate, 0.5));
    g.accept(Scans.odometryOnly(0, new Pose2D(0, 0, Math.PI / 2)));
    // 1 m along world +y while facing +y: forward motion (1, 0, 0) → σx = 0.1, σy = 0.03
    assertTrue(g.accept(Scans.odometryOnly(1, new Pose2D(0, 1, Math.PI / 2))));
    assertEquals(0.1, g.motionNoise().x(), 1e-12);
    assertEquals(0.03, g.motionNoise().y(), 1e-12);
    assertEquals(0.2, g.motionNoise().theta(), 1e-12);
  }

  private static void assertArrayEquals(boolean[] expected, boolean[] actual) {
    assertArrayEquals(expected, actual, "");
  }

  private static void assertArrayEquals(boolean[] expected, boolean[] actual, String what) {
    org.junit.jupiter.api.Assertions.assertArrayEquals(expected, actual,
        what + " " + java.util.Arrays.toString(actual));
  }

  private static final LaserParams LASER = Scans.laser(181, -Math.PI / 2, Math.PI / 180);

  /**
   * A robot driving along x at {@code speed} m/s in a 10 × 8 m room (a quarter of the beams see
   * the wall ahead), a scan every 0.1 s for 6 s (ranges ±1 cm), whose odometry reports the pose
   * of 2 s for the readings after it up to 4 s; which of those readings the gate of
   * {@code config} accepts.
   */
  private static List<Double> acceptedWhileFrozen(SlamConfig config, double speed) {
    UpdateGate gate = new UpdateGate(config);
    List<Double> accepted = new ArrayList<>();
    for (int k = 0; k < 60; k++) {
      double t = 0.1 * k;
      boolean frozen = k > 20 && k < 40;
      Pose2D truth = new Pose2D(2 + speed * t, 4, 0);
      Pose2D odometry = frozen ? new Pose2D(2 + speed * 2, 4, 0) : truth;
      float[] ranges = Scans.boxRoom(LASER, truth, 0, 0, 10, 8);
      for (int i = 0; i < ranges.length; i++) {
        ranges[i] += 0.01f * ((i + k) % 3 - 1); // ±1 cm of range noise
      }
      if (gate.accept(new LaserReading(t, odometry, LASER, ranges)) && frozen) {
        accepted.add(t);
      }
    }
    return accepted;
  }

  @Test
  void frozenOdometryWhileTheScansMoveIsTakenAsLostAndReadingsAreProcessed() {
    List<Double> frozen = acceptedWhileFrozen(SlamConfig.defaults(), 0.5);
    assertFalse(frozen.isEmpty(), "nothing processed in 2 s of frozen odometry");
    assertTrue(frozen.get(0) >= 2 + 0.1 * UpdateGate.FROZEN_REPEATS - 1e-9
        && frozen.get(0) >= 2 + 0.3 - 1e-9,
        "not before " + UpdateGate.FROZEN_REPEATS + " readings repeat the odometry: " + frozen);
    for (int k = 1; k < frozen.size(); k++) {
      assertTrue(frozen.get(k) - frozen.get(k - 1) >= 0.3 - 1e-9, "frozenUpdate apart: " + frozen);
    }
    assertTrue(frozen.size() >= 4, "about one every 0.3 s: " + frozen);
  }

  @Test
  void aRobotStandingStillIsNotProcessed() {
    assertEquals(List.of(), acceptedWhileFrozen(SlamConfig.defaults(), 0));
  }

  @Test
  void withFrozenUpdateOffTheGateWaitsForTheOdometryAsTheReferenceDoes() {
    assertEquals(List.of(), acceptedWhileFrozen(Scans.config(Parameter.frozenUpdate, 0), 0.5));
  }

  @Test
  void aScanFromAnotherMomentUnderUnchangedOdometryIsNotAFreeze() {
    // as in the Intel log: one scan far from its neighbours, the odometry pose repeated once
    UpdateGate gate = new UpdateGate(SlamConfig.defaults());
    Pose2D here = new Pose2D(3, 4, 0);
    gate.accept(new LaserReading(0, here, LASER, Scans.boxRoom(LASER, here, 0, 0, 10, 8)));
    Pose2D elsewhere = new Pose2D(6, 4, 0.5);
    assertFalse(gate.accept(
        new LaserReading(0.5, here, LASER, Scans.boxRoom(LASER, elsewhere, 0, 0, 10, 8))));
  }
}
