package org.stormslam.core.input;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.nio.file.Path;
import java.util.List;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.io.TempDir;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.TestData;

class SimbadCsvReaderTest {

  @TempDir Path dir;

  /** Four beams over [-1, 0.5] in steps of 0.5: (0.5 - -1) / 0.5 = 3 intervals, 4 ends. */
  private static final String LINE = "10, 0.1, -1, 0.5, 0.5, 1, 2, 0.25, 1.5, 2, inf, 0\n";

  private List<LaserReading> read(String text) throws IOException {
    return SimbadCsvReader.read(TestData.write(dir, "run.txt", text));
  }

  @Test
  void lineGivesLaserGeometryOdometryAndRawRanges() throws IOException {
    LaserReading r = read(LINE).get(0);
    LaserParams laser = r.laser();
    assertEquals(4, laser.beamCount());
    assertEquals(-1, laser.angleMin());
    assertEquals(0.5, laser.angleIncrement());
    assertEquals(0.1, laser.rangeMin());
    assertEquals(10, laser.rangeMax());
    assertEquals(Pose2D.ZERO, laser.mounting());
    assertEquals(new Pose2D(1, 2, 0.25), r.odometry());
    assertArrayEquals(new float[] {1.5f, 2f, Float.POSITIVE_INFINITY, 0f}, r.ranges());
  }

  @Test
  void stampIsTheReadingIndex() throws IOException {
    List<LaserReading> rs = read(LINE + "\n" + LINE + LINE);
    assertEquals(List.of(0.0, 1.0, 2.0), rs.stream().map(LaserReading::stamp).toList());
  }

  @Test
  void beamCountMayExcludeTheUpperEnd() throws IOException {
    assertEquals(3, read("10, 0.1, -1, 0.5, 0.5, 0, 0, 0, 1, 2, 3\n").get(0).laser().beamCount());
  }

  private String errorOf(String text) {
    return assertThrows(LogFormatException.class, () -> read(text)).getMessage();
  }

  @Test
  void beamCountThatTheAnglesDoNotImplyIsAnError() {
    String msg = errorOf(LINE + "10, 0.1, -1, 0.5, 0.5, 0, 0, 0, 1, 2\n");
    assertTrue(msg.endsWith("run.txt:2: 2 ranges, but the angles imply 3 or 4 beams"), msg);
  }

  @Test
  void tooFewFieldsOrNonNumbersAreErrors() {
    assertTrue(errorOf("10, 0.1, -1, 0.5, 0.5, 0, 0, 0\n").contains("found 8 fields"));
    assertTrue(errorOf("10, 0.1, -1, 0.5, 0.5, 1, 2, 0.25, 1.5, 2, x, 0\n")
        .contains("range 2: 'x' is not a number"));
    assertTrue(errorOf("10, 0.1, -1, 0.5, 0.5, 1, 2, 0.25, 1.5, 2, , 0\n")
        .contains("range 2: '' is not a number"));
  }

  @Test
  void impossibleLaserIsAnErrorOnItsLine() {
    assertTrue(errorOf("0.1, 10, -1, 0.5, 0.5, 1, 2, 0.25, 1.5, 2, 3, 0\n")
        .contains("run.txt:1: bad range limits"));
  }

  @Test
  void readsTheSimbadRun() throws IOException {
    List<LaserReading> rs = SimbadCsvReader.read(TestData.sharedOrSkip("simbad/simbad_1.txt"));
    assertEquals(300, rs.size());
    LaserParams laser = rs.get(0).laser();
    assertEquals(640, laser.beamCount());
    assertEquals(-Math.PI / 2, laser.angleMin(), 1e-12);
    assertEquals(Math.PI / 640, laser.angleIncrement(), 1e-12);
    assertEquals(100.0, laser.rangeMax());
    assertEquals(299.0, rs.get(299).stamp());
  }
}
