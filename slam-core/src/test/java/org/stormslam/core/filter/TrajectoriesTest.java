package org.stormslam.core.filter;

import static org.junit.jupiter.api.Assertions.assertEquals;

import java.util.ArrayList;
import java.util.List;
import java.util.Optional;
import org.junit.jupiter.api.Test;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;

class TrajectoriesTest {

  private static void assertPose(Pose2D expected, Pose2D actual) {
    assertEquals(expected.x(), actual.x(), 1e-12, "x of " + actual);
    assertEquals(expected.y(), actual.y(), 1e-12, "y of " + actual);
    assertEquals(0, Pose2D.normalizeAngle(expected.theta() - actual.theta()), 1e-12);
  }

  /** Odometry drives east 1 m per reading; the filter believes it started facing north. */
  private static final List<StampedPose> ODOM = List.of(
      new StampedPose(10, new Pose2D(5, 5, 0)),
      new StampedPose(11, new Pose2D(6, 5, 0)),
      new StampedPose(12, new Pose2D(7, 5, 0)),
      new StampedPose(13, new Pose2D(8, 5, Math.PI / 2)),
      new StampedPose(14, new Pose2D(8, 6, Math.PI / 2)));

  @Test
  void processedReadingsTakeNodePosesAndTheRestDeadReckon() {
    TrajectoryNode root = new TrajectoryNode(null, 0, 10, new Pose2D(0, 0, Math.PI / 2));
    TrajectoryNode leaf = new TrajectoryNode(root, 2, 12, new Pose2D(-0.5, 2.5, 1.5));
    List<StampedPose> t = Trajectories.assemble(ODOM, leaf, false, false);
    assertEquals(5, t.size());
    for (int k = 0; k < 5; k++) {
      assertEquals(ODOM.get(k).stamp(), t.get(k).stamp());
    }
    assertEquals(root.pose(), t.get(0).pose());
    // one metre "forward" from the root, which faces north
    assertPose(new Pose2D(0, 1, Math.PI / 2), t.get(1).pose());
    assertEquals(leaf.pose(), t.get(2).pose());
    // from the leaf: odom 2 → 3 is 1 m forward and a left quarter turn, 3 → 4 one more metre
    Pose2D p3 = leaf.pose().oplus(new Pose2D(1, 0, Math.PI / 2));
    assertPose(p3, t.get(3).pose());
    assertPose(p3.oplus(new Pose2D(1, 0, 0)), t.get(4).pose());
    assertPose(leaf.pose().oplus(ODOM.get(4).pose().ominus(ODOM.get(2).pose())),
        t.get(4).pose());
  }

  @Test
  void withBlendTheDeadReckoningBetweenTwoNodesEndsAtTheSecond() {
    // from the root, the odometry's 2 m reach (0, 2, π/2); the leaf's match is 0.5 m west and
    // north of that and turned 1.5 − π/2: reading 1, halfway along the travel, takes half of it
    TrajectoryNode root = new TrajectoryNode(null, 0, 10, new Pose2D(0, 0, Math.PI / 2));
    TrajectoryNode leaf = new TrajectoryNode(root, 2, 12, new Pose2D(-0.5, 2.5, 1.5));
    List<StampedPose> blended = Trajectories.assemble(ODOM, leaf, false, true);
    List<StampedPose> reckoned = Trajectories.assemble(ODOM, leaf, false, false);
    assertPose(new Pose2D(-0.25, 1.25, Math.PI / 2 + 0.5 * (1.5 - Math.PI / 2)),
        blended.get(1).pose());
    for (int k : new int[] {0, 2, 3, 4}) { // the nodes, and the readings after the leaf's
      assertEquals(reckoned.get(k), blended.get(k), "reading " + k);
    }
  }

  @Test
  void readingsBeforeTheFirstNodeKeepTheirOdometry() {
    TrajectoryNode only = new TrajectoryNode(null, 2, 12, new Pose2D(1, 1, 0));
    List<StampedPose> t = Trajectories.assemble(ODOM, only, false, false);
    assertEquals(ODOM.get(0).pose(), t.get(0).pose());
    assertEquals(ODOM.get(1).pose(), t.get(1).pose());
    assertEquals(only.pose(), t.get(2).pose());
    assertPose(new Pose2D(2, 1, Math.PI / 2), t.get(3).pose());
  }

  /**
   * Odometry that reports every metre as 1.05 m, along a 10 m drive east with a reading every
   * 0.5 m; the filter processed every other reading up to the 20th and matched the truth.
   */
  @Test
  void theReadingsBetweenProcessedOnesAreDeadReckonedAtTheScaleThePathMeasured() {
    List<StampedPose> odometry = new ArrayList<>();
    TrajectoryNode leaf = null;
    for (int k = 0; k <= 21; k++) {
      odometry.add(new StampedPose(k, new Pose2D(1.05 * 0.5 * k, 0, 0)));
      if (k % 2 == 0) {
        leaf = new TrajectoryNode(leaf, k, k, new Pose2D(0.5 * k, 3, 0));
      }
    }
    assertEquals(1 / 1.05, Trajectories.odometryScale(odometry, leaf), 1e-12);
    List<StampedPose> t = Trajectories.assemble(odometry, leaf, true, false);
    for (int k = 1; k < 20; k += 2) {
      assertPose(new Pose2D(0.5 * k, 3, 0), t.get(k).pose());
    }
    // as reported: 2.5 cm too far at each reading in between
    assertPose(new Pose2D(0.5 + 0.025, 3, 0), Trajectories.assemble(odometry, leaf, false, false)
        .get(1).pose());
    // after the last processed reading, as reported: the pose the filter answered online
    assertPose(new Pose2D(10 + 0.525, 3, 0), t.get(21).pose());
  }

  /**
   * A 4 m drive east, a reading every metre, processed at 0 and 4 (and the leaf at 4); the
   * odometry between reports the truth but the match at 4 is {@code miss} metres north of where
   * it says. A relocalizer that finds each reading 0.1 m south of its guess.
   */
  private static List<StampedPose> relocalized(double miss, double sigma, List<Integer> asked) {
    List<StampedPose> odometry = new ArrayList<>();
    for (int k = 0; k <= 5; k++) {
      odometry.add(new StampedPose(k, new Pose2D(k, 0, 0)));
    }
    TrajectoryNode root = new TrajectoryNode(null, 0, 0, Pose2D.ZERO);
    TrajectoryNode leaf = new TrajectoryNode(root, 4, 4, new Pose2D(4, miss, 0));
    Trajectories.Relocalizer south = (k, guess) -> {
      asked.add(k);
      return Optional.of(new Pose2D(guess.x(), guess.y() - 0.1, guess.theta()));
    };
    return Trajectories.assemble(odometry, leaf, false, true, south, sigma);
  }

  @Test
  void betweenProcessedReadingsTheMatchWeighsAsMuchAsTheDeadReckoningMissedBy() {
    List<Integer> asked = new ArrayList<>();
    List<StampedPose> t = relocalized(0.2, 0.1, asked);
    // halfway (reading 2) the dead reckoning's variance is taken as the whole miss squared,
    // 0.2², against the match's 0.1²: the pose goes 0.04 / (0.04 + 0.01) = 0.8 of the way to the
    // match; at a quarter (readings 1, 3) the variance is 4·¼·¾ of that, 0.03: 0.75 of the way
    double quarter = 0.75;
    assertPose(new Pose2D(1, 0.05 - quarter * 0.1, 0), t.get(1).pose());
    assertPose(new Pose2D(2, 0.1 - 0.8 * 0.1, 0), t.get(2).pose());
    assertPose(new Pose2D(3, 0.15 - quarter * 0.1, 0), t.get(3).pose());
    // the processed readings keep their match; after the leaf, the dead reckoning
    assertEquals(new Pose2D(4, 0.2, 0), t.get(4).pose());
    assertPose(new Pose2D(5, 0.2, 0), t.get(5).pose());
    assertEquals(List.of(1, 2, 3), asked);
  }

  @Test
  void whereTheDeadReckoningArrivedNothingIsMatched() {
    List<Integer> asked = new ArrayList<>();
    List<StampedPose> t = relocalized(0, 0.03, asked);
    assertEquals(List.of(), asked);
    for (int k = 0; k <= 5; k++) {
      assertPose(new Pose2D(k, 0, 0), t.get(k).pose());
    }
  }

  /** A 10 m drive whose odometry froze for most of two of its ten metres: a dropout. */
  @Test
  void odometryThatFrozeForAWhileIsNotAScaleError() {
    List<StampedPose> odometry = new ArrayList<>();
    TrajectoryNode leaf = null;
    double reported = 0;
    for (int k = 0; k <= 10; k++) {
      odometry.add(new StampedPose(k, new Pose2D(reported, 0, 0)));
      leaf = new TrajectoryNode(leaf, k, k, new Pose2D(k, 0, 0));
      reported += k == 3 || k == 7 ? 0.3 : 1.0;
    }
    assertEquals(1, Trajectories.odometryScale(odometry, leaf), 1e-12);
  }

  @Test
  void theScaleIsOneUntilTheOdometryHasTravelledFiveMetres() {
    List<StampedPose> odometry = List.of(new StampedPose(0, Pose2D.ZERO),
        new StampedPose(1, new Pose2D(4.9, 0, 0)));
    TrajectoryNode leaf = new TrajectoryNode(new TrajectoryNode(null, 0, 0, Pose2D.ZERO), 1, 1,
        new Pose2D(4.0, 0, 0));
    assertEquals(1, Trajectories.odometryScale(odometry, leaf));
    // a drive back reported as forward travel (sign lost) measures as travel of the same length
    List<StampedPose> longer = List.of(new StampedPose(0, Pose2D.ZERO),
        new StampedPose(1, new Pose2D(6, 0, 0)));
    TrajectoryNode back = new TrajectoryNode(new TrajectoryNode(null, 0, 0, Pose2D.ZERO), 1, 1,
        new Pose2D(-6, 0, 0));
    assertEquals(1, Trajectories.odometryScale(longer, back), 1e-12);
  }

  @Test
  void depthCountsTheNodesToTheRoot() {
    TrajectoryNode a = new TrajectoryNode(null, 0, 0, Pose2D.ZERO);
    TrajectoryNode b = new TrajectoryNode(a, 1, 1, Pose2D.ZERO);
    assertEquals(1, a.depth());
    assertEquals(2, b.depth());
    assertEquals(3, new TrajectoryNode(b, 4, 4, Pose2D.ZERO).depth());
  }
}
