package org.stormslam.core.wire;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertInstanceOf;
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
import org.stormslam.core.map.OccupancyMap;
import org.stormslam.core.sensor.LaserReading;
import org.yaml.snakeyaml.LoaderOptions;
import org.yaml.snakeyaml.Yaml;

/**
 * The golden vectors of testdata/wire (written by testdata/wire/generate.py, also checked by the
 * Python gateway's tests): valid frames decode to the manifest's values and re-encode to the
 * same bytes (legacy ones, version-1 map replies, to the version-2 layout of the same map);
 * invalid ones are refused with the manifest's error kind.
 */
class WireGoldenVectorsTest {

  static final Path VECTORS = repoRoot().resolve("testdata").resolve("wire");

  static Path repoRoot() {
    for (Path p = Path.of("").toAbsolutePath(); p != null; p = p.getParent()) {
      if (Files.isDirectory(p.resolve("testdata"))) {
        return p;
      }
    }
    throw new IllegalStateException("no testdata/ above " + Path.of("").toAbsolutePath());
  }

  @SuppressWarnings("unchecked")
  static List<Map<String, Object>> manifest() throws IOException {
    LoaderOptions options = new LoaderOptions();
    options.setCodePointLimit(64 * 1024 * 1024);
    Map<String, Object> m =
        new Yaml(options).load(Files.readString(VECTORS.resolve("vectors.json")));
    return (List<Map<String, Object>>) m.get("vectors");
  }

  @TestFactory
  Stream<DynamicTest> goldenVectors() throws IOException {
    List<DynamicTest> tests = new ArrayList<>();
    for (Map<String, Object> v : manifest()) {
      String file = (String) v.get("file");
      tests.add(DynamicTest.dynamicTest(file, () -> check(v, VECTORS.resolve(file))));
    }
    return tests.stream();
  }

  @SuppressWarnings("unchecked")
  private static void check(Map<String, Object> v, Path file) throws IOException {
    String type = (String) v.get("type");
    byte[] bytes = Files.readAllBytes(file);
    if (!(Boolean) v.get("valid")) {
      WireFormatException e =
          assertThrows(
              WireFormatException.class,
              () -> {
                if (type.equals("scan_file")) {
                  WireScanFileReader.read(file);
                } else {
                  WireCodec.decode(bytes);
                }
              });
      assertEquals(v.get("error"), e.kind().wireName(), e.getMessage());
      return;
    }
    if (type.equals("scan_file")) {
      List<ScanFrame> frames = WireScanFileReader.read(file);
      List<Map<String, Object>> expected = (List<Map<String, Object>>) v.get("frames");
      assertEquals(expected.size(), frames.size());
      for (int i = 0; i < frames.size(); i++) {
        checkScan(expected.get(i), frames.get(i));
      }
      return;
    }
    WireMessage m = WireCodec.decode(bytes);
    Map<String, Object> fields = (Map<String, Object>) v.get("message");
    switch (type) {
      case "scan" -> checkScan(fields, assertInstanceOf(ScanFrame.class, m));
      case "pose_reply" -> checkPose(fields, assertInstanceOf(PoseReply.class, m));
      case "map_reply" -> checkMap(fields, assertInstanceOf(MapReply.class, m));
      case "map_changes" -> checkChanges(fields, assertInstanceOf(MapChanges.class, m));
      case "map_ack" -> checkAck(fields, assertInstanceOf(MapAck.class, m));
      case "scan_refusal" -> checkRefusal(fields, assertInstanceOf(ScanRefusal.class, m));
      case "trajectory_reply" -> checkTrajectory(fields, assertInstanceOf(TrajectoryReply.class, m));
      default -> throw new AssertionError("unknown vector type " + type);
    }
    if (Boolean.TRUE.equals(v.get("legacy"))) {
      assertArrayEquals(((MapReply) m).map().cells(),
          ((MapReply) WireCodec.decode(WireCodec.encode(m))).map().cells());
    } else {
      assertArrayEquals(bytes, WireCodec.encode(m), "re-encoding differs");
    }
  }

  @SuppressWarnings("unchecked")
  private static void checkChanges(Map<String, Object> f, MapChanges c) {
    assertEquals(f.get("session"), c.session());
    assertEquals(num(f.get("step")).longValue(), c.step());
    assertEquals(num(f.get("base_step")).longValue(), c.baseStep());
    assertEquals(num(f.get("width")).intValue(), c.width());
    assertEquals(num(f.get("height")).intValue(), c.height());
    assertEquals(dbl(f.get("resolution")), c.resolution());
    assertEquals(dbl(f.get("origin_x")), c.originX());
    assertEquals(dbl(f.get("origin_y")), c.originY());
    assertEquals(num(f.get("base_column")).intValue(), c.baseColumn());
    assertEquals(num(f.get("base_row")).intValue(), c.baseRow());
    List<Map<String, Object>> patches = (List<Map<String, Object>>) f.get("patches");
    assertEquals(patches.size(), c.patches().size());
    for (int k = 0; k < patches.size(); k++) {
      Map<String, Object> p = patches.get(k);
      MapPatch q = c.patches().get(k);
      assertEquals(num(p.get("column")).intValue(), q.column());
      assertEquals(num(p.get("row")).intValue(), q.row());
      assertEquals(num(p.get("width")).intValue(), q.width());
      assertEquals(num(p.get("height")).intValue(), q.height());
      assertCells((List<?>) p.get("cells"), q.cells());
    }
  }

  private static void checkAck(Map<String, Object> f, MapAck a) {
    assertEquals(f.get("session"), a.session());
    assertEquals(num(f.get("step")).longValue(), a.step());
    assertEquals(f.get("whole_requested"), a.wholeRequested());
  }

  private static void checkRefusal(Map<String, Object> f, ScanRefusal r) {
    assertEquals(f.get("session"), r.session());
    assertEquals(num(f.get("sequence")).longValue(), r.sequence());
    assertEquals(f.get("reason"), r.reason().wireName());
    assertEquals(f.get("detail"), r.detail());
  }

  private static void assertCells(List<?> expected, byte[] cells) {
    assertEquals(expected.size(), cells.length);
    for (int i = 0; i < cells.length; i++) {
      assertEquals(num(expected.get(i)).byteValue(), cells[i], "cell " + i);
    }
  }

  private static void checkScan(Map<String, Object> f, ScanFrame s) {
    LaserReading r = s.reading();
    assertEquals(f.get("session"), s.session());
    assertEquals(num(f.get("sequence")).longValue(), s.sequence());
    assertEquals(dbl(f.get("stamp")), r.stamp());
    assertPose(f.get("odometry"), r.odometry().x(), r.odometry().y(), r.odometry().theta());
    assertPose(f.get("mounting"), r.laser().mounting().x(), r.laser().mounting().y(), r.laser().mounting().theta());
    assertEquals(dbl(f.get("angle_min")), r.laser().angleMin());
    assertEquals(dbl(f.get("angle_increment")), r.laser().angleIncrement());
    assertEquals(dbl(f.get("range_min")), r.laser().rangeMin());
    assertEquals(dbl(f.get("range_max")), r.laser().rangeMax());
    assertEquals(num(f.get("beam_count")).intValue(), r.laser().beamCount());
    List<?> bits = (List<?>) f.get("ranges_bits");
    assertEquals(bits.size(), r.ranges().length);
    for (int i = 0; i < bits.size(); i++) {
      assertEquals((int) num(bits.get(i)).longValue(), Float.floatToRawIntBits(r.ranges()[i]), "range " + i);
    }
  }

  @SuppressWarnings("unchecked")
  private static void checkPose(Map<String, Object> f, PoseReply p) {
    assertEquals(f.get("session"), p.session());
    assertEquals(num(f.get("step")).longValue(), p.step());
    assertEquals(num(f.get("sequence")).longValue(), p.sequence());
    assertPose(f.get("pose"), p.pose().x(), p.pose().y(), p.pose().theta());
    List<?> cov = (List<?>) f.get("covariance");
    for (int i = 0; i < 9; i++) {
      assertEquals(dbl(cov.get(i)), p.covariance()[i]);
    }
    List<Map<String, Object>> timings = (List<Map<String, Object>>) f.get("timings");
    assertEquals(timings.size(), p.timings().size());
    for (int i = 0; i < timings.size(); i++) {
      assertEquals(timings.get(i).get("name"), p.timings().get(i).name());
      assertEquals(dbl(timings.get(i).get("ms")), p.timings().get(i).millis());
    }
  }

  private static void checkMap(Map<String, Object> f, MapReply m) {
    OccupancyMap map = m.map();
    assertEquals(f.get("session"), m.session());
    assertEquals(num(f.get("step")).longValue(), m.step());
    assertEquals(num(f.get("width")).intValue(), map.width());
    assertEquals(num(f.get("height")).intValue(), map.height());
    assertEquals(dbl(f.get("resolution")), map.resolution());
    assertEquals(dbl(f.get("origin_x")), map.originX());
    assertEquals(dbl(f.get("origin_y")), map.originY());
    assertCells((List<?>) f.get("cells"), map.cells());
  }

  private static void checkTrajectory(Map<String, Object> f, TrajectoryReply t) {
    assertEquals(f.get("session"), t.session());
    assertEquals(num(f.get("step")).longValue(), t.step());
    assertEquals(f.get("settled"), t.settled());
    List<?> sequences = (List<?>) f.get("sequences");
    List<?> poses = (List<?>) f.get("poses");
    assertEquals(sequences.size(), t.size());
    assertEquals(poses.size(), t.size());
    for (int i = 0; i < t.size(); i++) {
      assertEquals(num(sequences.get(i)).longValue(), t.sequence(i), "sequence " + i);
      assertPose(poses.get(i), t.pose(i).x(), t.pose(i).y(), t.pose(i).theta());
    }
  }

  @Test
  void manifestListsEveryErrorKind() throws IOException {
    List<String> kinds = new ArrayList<>();
    for (Map<String, Object> v : manifest()) {
      if (!(Boolean) v.get("valid")) {
        kinds.add((String) v.get("error"));
      }
    }
    for (WireFormatException.Kind k : WireFormatException.Kind.values()) {
      assertTrue(kinds.contains(k.wireName()), "no vector for " + k.wireName());
    }
  }

  private static void assertPose(Object expected, double x, double y, double theta) {
    List<?> p = (List<?>) expected;
    assertEquals(dbl(p.get(0)), x);
    assertEquals(dbl(p.get(1)), y);
    assertEquals(dbl(p.get(2)), theta);
  }

  /** JSON numbers come back from SnakeYAML as Integer, Long, BigInteger, Double or (1e-05) String. */
  private static Number num(Object o) {
    return o instanceof Number n ? n : new java.math.BigDecimal(o.toString());
  }

  private static double dbl(Object o) {
    return o instanceof Number n ? n.doubleValue() : Double.parseDouble(o.toString());
  }
}
