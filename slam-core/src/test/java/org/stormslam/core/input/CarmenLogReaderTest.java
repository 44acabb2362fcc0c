package org.stormslam.core.input;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.nio.file.Path;
import java.util.List;
import java.util.Map;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.io.TempDir;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.TestData;

class CarmenLogReaderTest {

  private static final double EPS = 1e-12;

  @TempDir Path dir;

  private Path log(String text) {
    return TestData.write(dir, "test.clf", text);
  }

  private static final String FOUR_BEAMS =
      "FLASER 4 1.5 2.25 3 4.5 10 20 0.3 1 2 0.5 100.25 nohost 0.5\n";

  @Test
  void flaserReadingTakesStampOdometryAndRangesFromTheLine() throws IOException {
    LaserReading r = CarmenLogReader.read(log(FOUR_BEAMS)).get(0);
    assertEquals(100.25, r.stamp());
    assertEquals(new Pose2D(1, 2, 0.5), r.odometry(), "odom triple, not the x y θ triple");
    assertArrayEquals(new float[] {1.5f, 2.25f, 3f, 4.5f}, r.ranges());
  }

  @Test
  void evenBeamCountHasNoZeroBeamAndIsSymmetric() throws IOException {
    LaserParams laser = CarmenLogReader.read(log(FOUR_BEAMS)).get(0).laser();
    assertEquals(Math.PI / 4, laser.angleIncrement(), EPS);
    assertEquals(-3 * Math.PI / 8, laser.angleMin(), EPS);
    assertEquals(3 * Math.PI / 8, laser.beamAngle(3), EPS);
    assertEquals(0, laser.rangeMin());
    assertEquals(Pose2D.ZERO, laser.mounting());
  }

  @Test
  void oddBeamCountSpansExactlyHalfACircle() {
    LaserParams laser = CarmenLogReader.flaserGeometry(5, 10, Pose2D.ZERO);
    assertEquals(Math.PI / 4, laser.angleIncrement(), EPS);
    assertEquals(-Math.PI / 2, laser.angleMin(), EPS);
    assertEquals(0, laser.beamAngle(2), EPS);
    assertEquals(Math.PI / 2, laser.beamAngle(4), EPS);
  }

  @Test
  void commonBeamCountsGiveOneAndHalfDegreeSteps() {
    double degree = Math.PI / 180;
    assertEquals(degree, CarmenLogReader.flaserGeometry(180, 1, Pose2D.ZERO).angleIncrement(), EPS);
    assertEquals(degree, CarmenLogReader.flaserGeometry(181, 1, Pose2D.ZERO).angleIncrement(), EPS);
    assertEquals(degree / 2,
        CarmenLogReader.flaserGeometry(360, 1, Pose2D.ZERO).angleIncrement(), EPS);
    assertEquals(degree / 2,
        CarmenLogReader.flaserGeometry(361, 1, Pose2D.ZERO).angleIncrement(), EPS);
  }

  @Test
  void singleBeamPointsStraightAhead() {
    assertEquals(0, CarmenLogReader.flaserGeometry(1, 1, Pose2D.ZERO).beamAngle(0));
  }

  @Test
  void withoutRangeParamTheLargestFiniteRangeOfTheFileIsTheLimit() throws IOException {
    List<LaserReading> rs = CarmenLogReader.read(log(FOUR_BEAMS
        + "FLASER 2 7.5 inf 0 0 0 0 0 0 101 nohost 1\n"));
    assertEquals(7.5, rs.get(0).laser().rangeMax());
    assertEquals(7.5, rs.get(1).laser().rangeMax());
  }

  @Test
  void rangeParamSetsTheLimitWhereverItAppears() throws IOException {
    assertEquals(8.0, CarmenLogReader.read(log(FOUR_BEAMS
        + "PARAM robot_front_laser_max 8.0 nohost 0\n")).get(0).laser().rangeMax());
    assertEquals(30.0, CarmenLogReader.read(log(
        "PARAM laser_front_laser_max_range 30 nohost 0\n" + FOUR_BEAMS)).get(0).laser().rangeMax());
  }

  @Test
  void frontLaserOffsetBecomesTheMounting() throws IOException {
    LaserReading r = CarmenLogReader.read(log(
        "PARAM robot_frontlaser_offset 0.2 nohost 0\n" + FOUR_BEAMS)).get(0);
    assertEquals(new Pose2D(0.2, 0, 0), r.laser().mounting());
  }

  @Test
  void rangesAreKeptRawEvenWhenTheyAreNotReturns() throws IOException {
    LaserReading r = CarmenLogReader.read(log(
        "FLASER 5 nan -Infinity 0 -1 9 0 0 0 0 0 0 1 nohost 1\n")).get(0);
    assertArrayEquals(
        new float[] {Float.NaN, Float.NEGATIVE_INFINITY, 0f, -1f, 9f}, r.ranges());
  }

  @Test
  void robotLaserCarriesItsOwnGeometryAndMounting() throws IOException {
    String line = "ROBOTLASER1 0 -1.0 2.0 0.5 30 0.01 0 3 1 2 3 2 0.5 0.5 "
        + "1 2 1.5707963267948966 1 1 1.5707963267948966 0 0 0 0 0 12.5 host 3\n";
    LaserReading r = CarmenLogReader.read(log(line)).get(0);
    LaserParams laser = r.laser();
    assertEquals(3, laser.beamCount());
    assertEquals(-1.0, laser.angleMin());
    assertEquals(0.5, laser.angleIncrement());
    assertEquals(30, laser.rangeMax());
    assertEquals(new Pose2D(1, 1, Math.PI / 2), r.odometry());
    assertEquals(1, laser.mounting().x(), EPS);
    assertEquals(0, laser.mounting().y(), EPS);
    assertEquals(0, laser.mounting().theta(), EPS);
    assertEquals(12.5, r.stamp());
  }

  @Test
  void nonReadingLinesAreSkippedAndUnknownMessagesCounted() throws IOException {
    CarmenLogReader.CarmenLog parsed = CarmenLogReader.parse(log("""
        # a comment

        PARAM robot_use_laser on nohost 0
        ODOM 1 2 3 0 0 0 5.0 nohost 0
        SYNC tag
        TRUEPOS 1 2 3 1 2 3 5 nohost 0
        RLASER 1 2 0 0 0 0 0 0 1 nohost 1
        NMEAGGA whatever
        FOO 1 2
        FOO 3
        BAR
        """ + FOUR_BEAMS));
    assertEquals(1, parsed.readings().size());
    assertEquals(Map.of("BAR", 1, "FOO", 2), parsed.skippedMessages());
  }

  private String errorOf(String text) {
    return assertThrows(LogFormatException.class, () -> CarmenLogReader.read(log(text)))
        .getMessage();
  }

  @Test
  void wrongFieldCountNamesFileAndLine() {
    String msg = errorOf("# header\nFLASER 4 1 2 3 0 0 0 0 0 0 1 nohost 1\n");
    assertTrue(msg.startsWith(dir.resolve("test.clf") + ":2: "), msg);
    assertTrue(msg.contains("expected 15 fields, found 14"), msg);
  }

  @Test
  void nonNumericFieldIsAnError() {
    assertTrue(errorOf("FLASER 2 1 x 0 0 0 0 0 0 1 nohost 1\n").contains("range 1: 'x'"));
    assertTrue(errorOf("FLASER 2 1 2 0 0 0 0 0 0 1f nohost 1\n").contains("'1f'"),
        "Java's float suffix is not part of the syntax");
    assertTrue(errorOf("FLASER 2 1 0x10 0 0 0 0 0 0 1 nohost 1\n").contains("'0x10'"));
    assertTrue(errorOf("FLASER two 1 2\n").contains("beam count: 'two'"));
  }

  @Test
  void beamCountOutOfBoundsIsAnError() {
    assertTrue(errorOf("FLASER 0 0 0 0 0 0 0 1 nohost 1\n").contains("beam count 0 outside"));
    assertTrue(errorOf("FLASER 8193 1\n").contains("beam count 8193 outside [1, 8192]"));
  }

  @Test
  void malformedOdomAndRobotLaserAreErrorsToo() {
    assertTrue(errorOf("ODOM 1 2 3\n").contains("ODOM: expected 10 fields"));
    assertTrue(errorOf("ODOM 1 2 z 0 0 0 5 nohost 0\n").contains("'z'"));
    assertTrue(errorOf("ROBOTLASER1 0 -1 2 0.5 30 0.01 0 3 1 2 3 0 1 nohost\n")
        .contains("expected 27 fields"));
    assertTrue(errorOf("ROBOTLASER1 0 -1 2 0.5 30 0.01 0 3 1 2\n")
        .contains("line ends before the remission count"));
  }

  @Test
  void badValuesInAWellFormedLineAreErrorsOnThatLine() {
    assertTrue(errorOf("FLASER 1 1 0 0 0 0 0 0 nan nohost 1\n")
        .contains(":1: stamp is not finite"));
    assertTrue(errorOf("FLASER 1 inf 0 0 0 0 0 0 1 nohost 1\n")
        .contains(":1: cannot tell the laser's range limit"));
    assertTrue(errorOf("PARAM robot_front_laser_max -5 nohost 0\n").contains("must be positive"));
  }

  @Test
  void intelLogsLargestRangeBecomesItsLimit() throws IOException {
    List<LaserReading> rs = CarmenLogReader.read(TestData.sharedOrSkip("freiburg/intel.clf"));
    assertEquals(13631, rs.size());
    assertEquals(81.83f, (float) rs.get(0).laser().rangeMax());
  }

  @Test
  void readsTheAcesExcerpt() throws IOException {
    List<LaserReading> rs = CarmenLogReader.read(TestData.shipped("aces_300.clf"));
    assertEquals(336, rs.size());
    LaserReading first = rs.get(0);
    assertEquals(180, first.laser().beamCount());
    assertEquals(50.0, first.laser().rangeMax());
    assertEquals(70.2899, first.stamp(), 1e-9);
    assertEquals(new Pose2D(-0.000602, 0.012727, -1.570796), first.odometry());
    assertEquals(46.56f, first.ranges()[0]);
  }
}
