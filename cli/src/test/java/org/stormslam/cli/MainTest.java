package org.stormslam.cli;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.List;
import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.io.TempDir;
import org.stormslam.cli.Console.Outcome;
import org.stormslam.core.testing.TestData;

/**
 * The command line end to end. Runs use 5 particles (--particles 5) to stay quick; the
 * outputs do not depend on the particle count.
 */
class MainTest {

  @TempDir static Path out;

  private static Outcome mapRun;

  private static Outcome run(String... args) {
    return Console.capture(() -> Main.run(args));
  }

  private static String aces() {
    return TestData.shipped("aces_300.clf").toString();
  }

  @BeforeAll
  static void mapAces() {
    mapRun = run("map", aces(), "--serial", "--no-progress", "--particles", "5", "--out",
        out.resolve("run").toString());
  }

  @Test
  void mapWritesEveryOutput() throws IOException {
    assertEquals(0, mapRun.code(), mapRun.err());
    Path dir = out.resolve("run");
    for (String f : List.of("map.pgm", "map.yaml", "map.png", "trajectory.tum",
        "trajectory.clf", "timings.csv", "config.yaml")) {
      assertTrue(Files.isRegularFile(dir.resolve(f)), f + " missing");
      assertTrue(Files.size(dir.resolve(f)) > 0, f + " empty");
    }
    assertEquals(336, Files.readAllLines(dir.resolve("trajectory.tum")).size(),
        "one pose per input reading");
    List<String> timings = Files.readAllLines(dir.resolve("timings.csv"));
    assertTrue(timings.size() > 10, "a header and a row per processed reading");
    assertTrue(timings.get(0).startsWith("reading,"), timings.get(0));
    assertTrue(Files.readString(dir.resolve("config.yaml")).contains("particles: 5"));
    assertTrue(mapRun.out().contains("336 readings"), mapRun.out());
  }

  @Test
  void evalPrintsTheTranslationalError() {
    assertEquals(0, mapRun.code(), mapRun.err());
    Outcome e = run("eval", out.resolve("run/trajectory.tum").toString(),
        TestData.shipped("aces.relations").toString());
    assertEquals(0, e.code(), e.err());
    assertTrue(e.out().lines().anyMatch(l -> l.contains("translation")), e.out());
  }

  @Test
  void anUnknownParameterFailsAndNamesTheKey() {
    Outcome r = run("map", aces(), "--serial", "--no-progress", "--set", "nosuchkey=1",
        "--out", out.resolve("bad").toString());
    assertEquals(2, r.code());
    assertTrue(r.err().contains("nosuchkey"), r.err());
    assertTrue(!r.err().contains("\tat "), "no stack trace: " + r.err());
  }

  @Test
  void mapWithoutSerialIsAUsageError() {
    Outcome r = run("map", aces(), "--no-progress", "--out", out.resolve("noserial").toString());
    assertEquals(2, r.code());
    assertTrue(r.err().contains("--serial"), r.err());
    assertTrue(Files.notExists(out.resolve("noserial/map.pgm")));
  }

  @Test
  void theOutputsDoNotDependOnTheThreads() throws IOException {
    for (String t : List.of("1", "3")) {
      Outcome r = run("map", aces(), "--serial", "--no-progress", "--particles", "5",
          "--threads", t, "--out", out.resolve("threads" + t).toString());
      assertEquals(0, r.code(), r.err());
    }
    for (String f : List.of("trajectory.tum", "trajectory.clf", "map.pgm", "map.yaml",
        "config.yaml")) {
      assertEquals(-1L, Files.mismatch(out.resolve("threads1").resolve(f),
          out.resolve("threads3").resolve(f)), f + " differs between --threads 1 and 3");
    }
  }

  @Test
  void zeroThreadsIsAUsageError() {
    Outcome r = run("map", aces(), "--serial", "--no-progress", "--threads", "0",
        "--out", out.resolve("nothreads").toString());
    assertEquals(2, r.code());
    assertTrue(r.err().contains("--threads"), r.err());
    assertTrue(Files.notExists(out.resolve("nothreads")));
  }

  @Test
  void aMissingInputFileFails() {
    Outcome r = run("map", out.resolve("nothere.clf").toString(), "--serial", "--no-progress",
        "--out", out.resolve("missing").toString());
    assertEquals(2, r.code());
    assertEquals("stormslam: " + out.resolve("nothere.clf") + ": no such file", r.err().strip());
  }
}
