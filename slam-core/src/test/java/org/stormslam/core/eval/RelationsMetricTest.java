package org.stormslam.core.eval;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.List;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.io.TempDir;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.input.LogFormatException;
import org.stormslam.core.testing.TestData;

class RelationsMetricTest {

  private static final double EPS = 1e-12;

  @TempDir Path dir;

  /** A robot driving 1 m east per second, turning 0.1 rad per second, from (0, 0, 0). */
  private static List<StampedPose> curve(int n) {
    List<StampedPose> poses = new ArrayList<>();
    Pose2D p = Pose2D.ZERO;
    for (int i = 0; i < n; i++) {
      poses.add(new StampedPose(i, p));
      p = p.oplus(new Pose2D(1, 0, 0.1));
    }
    return poses;
  }

  /** Relations between consecutive poses whose true motion is {@code truth}. */
  private static List<Relation> consecutive(int n, Pose2D truth) {
    List<Relation> relations = new ArrayList<>();
    for (int i = 0; i + 1 < n; i++) {
      relations.add(new Relation(i, i + 1, truth));
    }
    return relations;
  }

  @Test
  void perfectTrajectoryHasNoError() {
    RelationsResult r = RelationsMetric.evaluate(
        curve(10), consecutive(10, new Pose2D(1, 0, 0.1)), RelationsMetric.DEFAULT_TOLERANCE);
    assertEquals(9, r.used());
    assertEquals(0, r.transMean(), EPS);
    assertEquals(0, r.transStd(), EPS);
    assertEquals(0, r.rotMeanDeg(), EPS);
    assertEquals(0, r.rotSqMean(), EPS);
  }

  @Test
  void everyRelationOffByTenCentimetres() {
    RelationsResult r = RelationsMetric.evaluate(
        curve(10), consecutive(10, new Pose2D(1.1, 0, 0.1)), RelationsMetric.DEFAULT_TOLERANCE);
    assertEquals(0.1, r.transMean(), 1e-12);
    assertEquals(0, r.transStd(), 1e-12);
    assertEquals(0.01, r.transSqMean(), 1e-12);
    assertEquals(0, r.rotMeanDeg(), 1e-9);
  }

  @Test
  void rotationErrorIsInDegrees() {
    List<StampedPose> straight = List.of(
        new StampedPose(0, Pose2D.ZERO), new StampedPose(1, new Pose2D(1, 0, 0)));
    RelationsResult r = RelationsMetric.evaluate(straight,
        List.of(new Relation(0, 1, new Pose2D(1, 0, Math.toRadians(2)))), 1e-3);
    assertEquals(0, r.transMean(), EPS);
    assertEquals(2, r.rotMeanDeg(), 1e-9);
    assertEquals(4, r.rotSqMean(), 1e-9);
    assertTrue(Double.isNaN(r.rotStdDeg()), "one relation has no sample deviation");
  }

  @Test
  void errorsOfTenAndThirtyCentimetres() {
    List<StampedPose> poses = List.of(new StampedPose(0, Pose2D.ZERO),
        new StampedPose(1, new Pose2D(1, 0, 0)), new StampedPose(2, new Pose2D(2, 0, 0)));
    RelationsResult r = RelationsMetric.evaluate(poses, List.of(
        new Relation(0, 1, new Pose2D(1, 0.1, 0)), new Relation(1, 2, new Pose2D(1.3, 0, 0))),
        1e-3);
    assertEquals(0.2, r.transMean(), 1e-12);
    assertEquals(Math.sqrt(0.02), r.transStd(), 1e-12);
    assertEquals(0.05, r.transSqMean(), 1e-12);
    assertEquals(Math.sqrt(2 * 0.04 * 0.04), r.transSqStd(), 1e-12);
  }

  @Test
  void stampsWithoutAPoseWithinToleranceAreMissing() {
    List<StampedPose> poses = curve(3);
    List<Relation> relations = List.of(
        new Relation(0.0009, 1, new Pose2D(1, 0, 0.1)),
        new Relation(1, 2.0011, new Pose2D(1, 0, 0.1)),
        new Relation(5, 6, new Pose2D(1, 0, 0.1)));
    RelationsResult r = RelationsMetric.evaluate(poses, relations, 1e-3);
    assertEquals(3, r.relations());
    assertEquals(1, r.used());
    assertEquals(2, r.missing());
    assertEquals(0, r.transMean(), EPS);
  }

  @Test
  void nearestStampWins() {
    List<StampedPose> poses = List.of(new StampedPose(1.0008, new Pose2D(5, 0, 0)),
        new StampedPose(1.0, new Pose2D(9, 9, 0)), new StampedPose(2, new Pose2D(6, 0, 0)));
    RelationsResult r = RelationsMetric.evaluate(poses,
        List.of(new Relation(1.0005, 2, new Pose2D(1, 0, 0))), 1e-3);
    assertEquals(0, r.transMean(), EPS, "matched 1.0008 (0.3 ms away), not 1.0 (0.5 ms)");
  }

  @Test
  void exactStampsMatchWithZeroToleranceAndNegativeToleranceIsRefused() {
    List<Relation> one = List.of(new Relation(0, 1, new Pose2D(1, 0, 0.1)));
    assertEquals(1, RelationsMetric.evaluate(curve(2), one, 0).used());
    assertThrows(IllegalArgumentException.class,
        () -> RelationsMetric.evaluate(curve(2), one, -1));
  }

  @Test
  void noUsableRelationGivesNaN() {
    RelationsResult r = RelationsMetric.evaluate(curve(2),
        List.of(new Relation(7, 8, Pose2D.ZERO)), 1e-3);
    assertEquals(1, r.missing());
    assertTrue(Double.isNaN(r.transMean()));
  }

  @Test
  void formatReadsAsASentence() {
    RelationsResult r = new RelationsResult(
        1279, 1279, 0, 0.05234, 0.04111, 1.234, 0.981, 0.0044, 0.0061, 2.47, 3.1);
    assertEquals("translation 0.0523 ± 0.0411 m, rotation 1.23 ± 0.98 deg, over 1279 relations "
        + "(0 without a pose); squared: translation 0.00440 ± 0.00610 m², "
        + "rotation 2.470 ± 3.100 deg²", r.format());
    assertEquals(r.format(), r.toString());
  }

  @Test
  void readsTheAcesRelations() throws IOException {
    List<Relation> relations = RelationsMetric.readRelations(TestData.shipped("aces.relations"));
    assertEquals(1279, relations.size());
    assertEquals(new Relation(90.239599, 90.719599, new Pose2D(0.422330, -0.000750, 0.017260)),
        relations.get(0));
  }

  @Test
  void malformedRelationLineIsAnError() {
    Path file = TestData.write(dir, "bad.relations", "1 2 0.1 0 0 0 0\n");
    assertTrue(assertThrows(LogFormatException.class, () -> RelationsMetric.readRelations(file))
        .getMessage().endsWith("bad.relations:1: relation (t1 t2 x y z roll pitch yaw): "
            + "expected 8 fields, found 7"));
  }

  @Test
  void evaluatesAFileEndToEnd() throws IOException {
    Path file = TestData.write(dir, "r.relations", "0 1 1.1 0 0 0 0 0.1\n");
    assertEquals(0.1, RelationsMetric.evaluate(curve(2), file).transMean(), 1e-12);
  }
}
