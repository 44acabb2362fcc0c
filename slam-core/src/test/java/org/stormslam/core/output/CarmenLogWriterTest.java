package org.stormslam.core.output;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.List;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.io.TempDir;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.input.CarmenLogReader;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.TestData;

class CarmenLogWriterTest {

  @TempDir Path dir;

  private static LaserReading reading(double stamp, float... ranges) {
    return new LaserReading(stamp, new Pose2D(1, 2, 0.5),
        CarmenLogReader.flaserGeometry(ranges.length, 50, Pose2D.ZERO), ranges);
  }

  @Test
  void lineHasCorrectedPoseThenOdometryAndPlainDecimals() {
    String line = CarmenLogWriter.flaserLine(
        reading(70.2899, 46.56f, 1e-5f, Float.POSITIVE_INFINITY, Float.NaN),
        new Pose2D(-0.25, 3, 1e-7));
    assertEquals("FLASER 4 46.56 0.00001 inf nan -0.25 3.0 0.0000001 1.0 2.0 0.5 "
        + "70.2899 nohost 70.2899", line);
  }

  @Test
  void roundTripsTheAcesExcerptThroughTheReader() throws IOException {
    List<LaserReading> readings = CarmenLogReader.read(TestData.shipped("aces_300.clf"));
    List<StampedPose> corrected = new ArrayList<>();
    for (int i = 0; i < readings.size(); i += 3) {
      Pose2D odom = readings.get(i).odometry();
      corrected.add(new StampedPose(readings.get(i).stamp(), odom.oplus(new Pose2D(0.1, 0, 0))));
    }
    Path file = dir.resolve("corrected.clf");
    CarmenLogWriter.writeCorrected(readings, corrected, file);

    List<LaserReading> back = CarmenLogReader.read(file);
    assertEquals(corrected.size(), back.size());
    for (int k = 0; k < back.size(); k++) {
      LaserReading original = readings.get(3 * k);
      assertEquals(original.stamp(), back.get(k).stamp());
      assertEquals(original.odometry(), back.get(k).odometry());
      assertEquals(original.laser(), back.get(k).laser());
      assertArrayEquals(original.ranges(), back.get(k).ranges());
    }
    String[] first = Files.readAllLines(file).stream()
        .filter(l -> l.startsWith("FLASER")).findFirst().orElseThrow().split(" ");
    Pose2D written = new Pose2D(Double.parseDouble(first[182]), Double.parseDouble(first[183]),
        Double.parseDouble(first[184]));
    assertEquals(corrected.get(0).pose(), written);
  }

  @Test
  void rangeLimitAndMountingSurviveEvenWhenNoRangeReachesTheLimit() throws IOException {
    LaserParams laser = CarmenLogReader.flaserGeometry(2, 8, new Pose2D(0.3, 0, 0));
    LaserReading r = new LaserReading(1, Pose2D.ZERO, laser, new float[] {1, 2});
    Path file = dir.resolve("c.clf");
    CarmenLogWriter.writeCorrected(List.of(r), List.of(new StampedPose(1, Pose2D.ZERO)), file);
    assertEquals(laser, CarmenLogReader.read(file).get(0).laser());
  }

  @Test
  void poseWithoutAReadingOfItsStampIsRefused() {
    List<LaserReading> readings = List.of(reading(1, 1f), reading(2, 1f));
    String msg = assertThrows(IllegalArgumentException.class, () -> CarmenLogWriter.writeCorrected(
        readings, List.of(new StampedPose(1.5, Pose2D.ZERO)), dir.resolve("x.clf")))
        .getMessage();
    assertTrue(msg.startsWith("corrected pose at stamp 1.5 has no reading"), msg);
  }

  @Test
  void laserThatFlaserCannotExpressIsRefused() {
    LaserParams simbadLike = new LaserParams(4, -Math.PI / 2, Math.PI / 4, 0.1, 100, Pose2D.ZERO);
    LaserReading r = new LaserReading(0, Pose2D.ZERO, simbadLike, new float[4]);
    String msg = assertThrows(IllegalArgumentException.class, () -> CarmenLogWriter.writeCorrected(
        List.of(r), List.of(new StampedPose(0, Pose2D.ZERO)), dir.resolve("x.clf"))).getMessage();
    // FLASER puts 4 beams at -67.5°, -22.5°, 22.5°, 67.5°; these are half a beam clockwise
    assertTrue(msg.contains("4 beams from -67.500° every 45.0000°"), msg);
    assertTrue(msg.contains("start at -90.000° every 45.0000° (its first beam -0.50 beams off)"),
        msg);
  }
}
