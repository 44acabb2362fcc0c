package org.stormslam.core.output;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.List;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.io.TempDir;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.input.LogFormatException;
import org.stormslam.core.input.TrajectoryReader;
import org.stormslam.core.testing.TestData;

class TrajectoryTumTest {

  @TempDir Path dir;

  @Test
  void lineHasEightSingleSpacedColumnsWithYawAsQuaternion() {
    String line =
        TrajectoryWriter.tumLine(new StampedPose(70.2899, new Pose2D(1, -2, Math.PI / 2)));
    assertEquals("70.289900 1.0000000000 -2.0000000000 0 0 0 0.7071067812 0.7071067812", line);
  }

  @Test
  void negativeZeroIsWrittenAsZero() {
    assertEquals("0.000000 0.0000000000 0.0000000000 0 0 0 0.0000000000 1.0000000000",
        TrajectoryWriter.tumLine(new StampedPose(0, new Pose2D(-0.0, -0.0, -0.0))));
  }

  @Test
  void valuesAreTheirExactBinaryValueRoundedAsTheGatewayWritesThem() {
    // the double nearest -20.84933320295 lies below it: …029 (Java's %.10f wrote …030)
    assertEquals("-20.8493332029", TrajectoryWriter.fixed(-20.84933320295, 10));
    assertEquals("0.1250000000", TrajectoryWriter.fixed(0.125, 10));
    assertEquals("0.12", TrajectoryWriter.fixed(0.125, 2)); // an exact tie: to even
    assertEquals("0.38", TrajectoryWriter.fixed(0.375, 2));
    assertEquals("-0.0000000000", TrajectoryWriter.fixed(-1e-12, 10));
    assertEquals("1112.130000", TrajectoryWriter.fixed(1112.13, 6));
  }

  @Test
  void roundTripsWithin1e9() throws IOException {
    List<StampedPose> poses = List.of(
        new StampedPose(1.5, new Pose2D(0.123456789012, -45.987654321, 3.1)),
        new StampedPose(2.000001, new Pose2D(-1e-7, 1234.5, -3.14159)),
        new StampedPose(3, new Pose2D(0, 0, -Math.PI)));
    Path file = dir.resolve("t.tum");
    TrajectoryWriter.writeTum(poses, file);
    for (String line : Files.readAllLines(file)) {
      assertEquals(8, line.split(" ").length, line);
      assertTrue(!line.endsWith(" ") && !line.contains("  "), line);
    }
    List<StampedPose> back = TrajectoryReader.readTum(file);
    assertEquals(poses.size(), back.size());
    for (int i = 0; i < poses.size(); i++) {
      Pose2D p = poses.get(i).pose();
      Pose2D q = back.get(i).pose();
      assertEquals(poses.get(i).stamp(), back.get(i).stamp(), 1e-7);
      assertEquals(p.x(), q.x(), 1e-9);
      assertEquals(p.y(), q.y(), 1e-9);
      assertEquals(0, Pose2D.normalizeAngle(p.theta() - q.theta()), 1e-9);
    }
  }

  @Test
  void readerTakesTheYawOfAnyQuaternionAndSkipsComments() throws IOException {
    double s = Math.sqrt(0.5);
    Path file = TestData.write(dir, "t.tum", "# stamp x y z qx qy qz qw\n\n"
        + "5 1 2 9 0 0 " + (-s) + " " + s + "\n");
    StampedPose p = TrajectoryReader.readTum(file).get(0);
    assertEquals(5, p.stamp());
    assertEquals(new Pose2D(1, 2, 0), new Pose2D(p.pose().x(), p.pose().y(), 0));
    assertEquals(-Math.PI / 2, p.pose().theta(), 1e-12);
  }

  @Test
  void malformedLinesAreErrors() {
    Path file = TestData.write(dir, "bad.tum", "1 2 3 4 5 6 7\n");
    assertTrue(assertThrows(LogFormatException.class, () -> TrajectoryReader.readTum(file))
        .getMessage().endsWith("bad.tum:1: TUM pose: expected 8 fields, found 7"));
    Path nan = TestData.write(dir, "nan.tum", "1 nan 0 0 0 0 0 1\n");
    assertTrue(assertThrows(LogFormatException.class, () -> TrajectoryReader.readTum(nan))
        .getMessage().endsWith("nan.tum:1: field 2 is not finite: nan"));
  }
}
