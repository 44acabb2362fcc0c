package org.stormslam.core.input;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.List;
import java.util.Map;
import java.util.stream.Stream;
import org.junit.jupiter.api.DynamicTest;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.TestFactory;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.wire.ScanFrame;
import org.stormslam.core.wire.WireScanFileReader;
import org.yaml.snakeyaml.LoaderOptions;
import org.yaml.snakeyaml.Yaml;

/**
 * The shared reader vectors of testdata/readers (README.md there has the rules), which the
 * Python gateway's readers pass too: each input yields exactly the listed readings, or fails
 * with a {@link LogFormatException} naming {@code file:line}.
 */
class SharedReaderVectorsTest {

  static final Path VECTORS = repoRoot().resolve("testdata").resolve("readers");

  static Path repoRoot() {
    for (Path p = Path.of("").toAbsolutePath(); p != null; p = p.getParent()) {
      if (Files.isDirectory(p.resolve("testdata"))) {
        return p;
      }
    }
    throw new IllegalStateException("no testdata/ above " + Path.of("").toAbsolutePath());
  }

  @FunctionalInterface
  interface Reader {
    List<LaserReading> read(Path path) throws IOException;
  }

  @SuppressWarnings("unchecked")
  @TestFactory
  Stream<DynamicTest> sharedVectors() throws IOException {
    LoaderOptions options = new LoaderOptions();
    options.setCodePointLimit(64 * 1024 * 1024);
    Map<String, Object> manifest = new Yaml(options).load(Files.readString(VECTORS.resolve("vectors.json")));
    List<DynamicTest> tests = new ArrayList<>();
    for (Map<String, Object> v : (List<Map<String, Object>>) manifest.get("vectors")) {
      String input = (String) v.get("input");
      Reader reader = v.get("reader").equals("carmen") ? CarmenLogReader::read : SimbadCsvReader::read;
      tests.add(DynamicTest.dynamicTest(input, () -> check(v, reader, VECTORS.resolve(input))));
    }
    return tests.stream();
  }

  /**
   * testdata/readers/aces_300.bin is data/aces_300.clf read by the Python gateway and written as
   * wire frames: both readers give the same bits on a real log.
   */
  @Test
  void carmenReaderAgreesWithThePythonReaderOnAces300() throws IOException {
    Path root = repoRoot();
    List<LaserReading> java = CarmenLogReader.read(root.resolve("data").resolve("aces_300.clf"));
    List<ScanFrame> python = WireScanFileReader.read(VECTORS.resolve("aces_300.bin"));
    assertEquals(python.size(), java.size());
    for (int i = 0; i < java.size(); i++) {
      LaserReading a = java.get(i);
      LaserReading b = python.get(i).reading();
      assertEquals(b.stamp(), a.stamp(), "stamp " + i);
      assertEquals(b.odometry(), a.odometry(), "odometry " + i);
      assertEquals(b.laser(), a.laser(), "laser " + i);
      assertArrayEquals(b.ranges(), a.ranges(), "ranges " + i);
    }
  }

  @SuppressWarnings("unchecked")
  private static void check(Map<String, Object> v, Reader reader, Path input) throws IOException {
    if (v.containsKey("error_line")) {
      LogFormatException e = assertThrows(LogFormatException.class, () -> reader.read(input));
      String where = input.getFileName() + ":" + v.get("error_line") + ": ";
      assertTrue(e.getMessage().contains(where), "expected '" + where + "' in: " + e.getMessage());
      return;
    }
    List<Map<String, Object>> expected = (List<Map<String, Object>>) v.get("readings");
    List<LaserReading> got = reader.read(input);
    assertEquals(expected.size(), got.size(), "number of readings");
    for (int i = 0; i < got.size(); i++) {
      checkReading(expected.get(i), got.get(i), "reading " + i);
    }
  }

  private static void checkReading(Map<String, Object> f, LaserReading r, String what) {
    assertEquals(dbl(f.get("stamp")), r.stamp(), what + " stamp");
    List<?> odom = (List<?>) f.get("odometry");
    assertEquals(dbl(odom.get(0)), r.odometry().x(), what + " odometry x");
    assertEquals(dbl(odom.get(1)), r.odometry().y(), what + " odometry y");
    assertEquals(dbl(odom.get(2)), r.odometry().theta(), what + " odometry theta");
    List<?> mount = (List<?>) f.get("mounting");
    assertEquals(dbl(mount.get(0)), r.laser().mounting().x(), 1e-12, what + " mounting x");
    assertEquals(dbl(mount.get(1)), r.laser().mounting().y(), 1e-12, what + " mounting y");
    assertEquals(dbl(mount.get(2)), r.laser().mounting().theta(), 1e-12, what + " mounting theta");
    assertEquals(dbl(f.get("angle_min")), r.laser().angleMin(), what + " angle_min");
    assertEquals(dbl(f.get("angle_increment")), r.laser().angleIncrement(), what + " angle_increment");
    assertEquals(dbl(f.get("range_min")), r.laser().rangeMin(), what + " range_min");
    assertEquals(dbl(f.get("range_max")), r.laser().rangeMax(), what + " range_max");
    assertEquals(((Number) f.get("beam_count")).intValue(), r.laser().beamCount(), what + " beam count");
    List<?> bits = (List<?>) f.get("ranges_bits");
    for (int i = 0; i < bits.size(); i++) {
      assertEquals(
          (int) ((Number) bits.get(i)).longValue(),
          Float.floatToRawIntBits(r.ranges()[i]),
          what + " range " + i);
    }
  }

  /** JSON numbers come back from SnakeYAML as Integer, Long, Double or (e.g. 1e-05) String. */
  private static double dbl(Object o) {
    return o instanceof Number n ? n.doubleValue() : Double.parseDouble(o.toString());
  }
}
