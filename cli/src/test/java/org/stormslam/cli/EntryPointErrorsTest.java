package org.stormslam.cli;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.List;
import java.util.function.Function;
import java.util.stream.Stream;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.io.TempDir;
import org.junit.jupiter.params.ParameterizedTest;
import org.junit.jupiter.params.provider.Arguments;
import org.junit.jupiter.params.provider.MethodSource;
import org.stormslam.cli.Console.Outcome;
import org.stormslam.cli.local.LocalMapCommand;
import org.stormslam.core.testing.TestData;

/**
 * Every input, parameter and output folder that cannot be used stops both {@code map} entry
 * points — the serial core and the local topology — before any work, with exit status 2 and one
 * line naming the file (or option) and the reason; never a stack trace, never an output file.
 * (The local runner fails before it starts a server, so these run in milliseconds.)
 */
class EntryPointErrorsTest {

  @TempDir static Path dir;

  /** The two ways to run {@code map}: arguments → outcome. */
  private static final Function<List<String>, Outcome> SERIAL = args -> Console.capture(
      () -> Main.run(Stream.concat(Stream.of("map", "--serial"), args.stream())
          .toArray(String[]::new)));
  private static final Function<List<String>, Outcome> LOCAL = args -> Console.capture(
      () -> CommandLines.execute(new LocalMapCommand(), args.toArray(String[]::new)));

  static Stream<Arguments> entryPoints() {
    return Stream.of(Arguments.of("serial", SERIAL), Arguments.of("local", LOCAL));
  }

  private static Outcome map(Function<List<String>, Outcome> entryPoint, Path input,
      Path out, String... options) {
    List<String> args = new ArrayList<>(List.of(input.toString(), "--no-progress", "--out",
        out.toString()));
    args.addAll(List.of(options));
    return entryPoint.apply(args);
  }

  /** Exit 2, one line {@code stormslam: <expected>...}, nothing written. */
  private static void assertRefused(Outcome r, Path out, String expected) {
    assertEquals(2, r.code(), r.err());
    List<String> lines = r.err().lines().toList();
    assertEquals(1, lines.size(), "one line: " + r.err());
    assertTrue(lines.get(0).startsWith("stormslam: " + expected), r.err());
    assertFalse(Files.exists(out.resolve("map.pgm")), "no outputs");
  }

  private static Path aces() {
    return TestData.shipped("aces_300.clf");
  }

  @ParameterizedTest(name = "{0}")
  @MethodSource("entryPoints")
  void unusableInputsNameTheFileAndTheReason(String mode, Function<List<String>, Outcome> map)
      throws IOException {
    Path out = dir.resolve(mode + "-inputs");
    Path missing = dir.resolve("nothere.clf");
    assertRefused(map(map, missing, out), out, missing + ": no such file");
    Path folder = Files.createDirectories(dir.resolve("folder"));
    assertRefused(map(map, folder, out), out, folder + ": is a directory");
    Path empty = TestData.write(dir, "empty.clf", "");
    assertRefused(map(map, empty, out), out,
        empty + ": empty file: not a bag, CARMEN log, Simbad CSV or wire file");
    Path binary = dir.resolve("random.dat");
    Files.write(binary, new byte[] {(byte) 0xff, (byte) 0xfe, 0, (byte) 0x81, '\n'});
    assertRefused(map(map, binary, out), out,
        binary + ":1: not a bag, CARMEN log, Simbad CSV or wire file (not UTF-8 text)");
    Path truncated = TestData.write(dir, "truncated.clf", "# cut short\nFLASER 3 1 2\n");
    assertRefused(map(map, truncated, out), out,
        truncated + ":2: FLASER with 3 beams: expected 14 fields, found 4");
    Path noBeams = TestData.write(dir, "no-beams.clf", "FLASER 0 0 0 0 0 0 0 1 nohost 1\n");
    assertRefused(map(map, noBeams, out), out, noBeams + ":1: beam count 0 outside [1, 8192]");
  }

  @ParameterizedTest(name = "{0}")
  @MethodSource("entryPoints")
  void aBagNeedsTheGatewayAndSaysSoWhenItIsMissing(String mode,
      Function<List<String>, Outcome> map) throws IOException {
    Path out = dir.resolve(mode + "-bag");
    Path bag = dir.resolve("scans.bag");
    Files.writeString(bag, "#ROSBAG V2.0\n");
    String root = System.getProperty("stormslam.root");
    System.setProperty("stormslam.root", dir.resolve("no-venv-here").toString());
    try {
      assertRefused(map(map, bag, out), out,
          bag + ": a bag, and the gateway that converts bags is not installed");
    } finally {
      if (root == null) {
        System.clearProperty("stormslam.root");
      } else {
        System.setProperty("stormslam.root", root);
      }
    }
  }

  @ParameterizedTest(name = "{0}")
  @MethodSource("entryPoints")
  void badParametersAreRefusedWithTheKeyAndIntegersPrintAsIntegers(String mode,
      Function<List<String>, Outcome> map) {
    Path out = dir.resolve(mode + "-parameters");
    assertRefused(map(map, aces(), out, "--particles", "-5"), out,
        "command line: particles: -5 is outside [1, 100000]");
    assertRefused(map(map, aces(), out, "--set", "nosuchkey=1"), out,
        "command line: nosuchkey: unknown parameter");
    Path config = TestData.write(dir, "bad.yaml", "nosuchkey: 1\n");
    assertRefused(map(map, aces(), out, "--config", config.toString()), out,
        config + ": nosuchkey: unknown parameter");
  }

  @ParameterizedTest(name = "{0}")
  @MethodSource("entryPoints")
  void anUnusableOutputFolderIsFoundBeforeAnyWork(String mode,
      Function<List<String>, Outcome> map) {
    Path file = TestData.write(dir, mode + "-a-file", "x");
    assertRefused(map(map, aces(), file), file,
        file + ": exists and is not a directory (--out needs a folder)");
    Path under = file.resolve("out");
    assertRefused(map(map, aces(), under), under, under + ": cannot write there (not a directory)");
  }

  @Test
  void theTopologysOptionsAreCheckedBeforeAServerStarts() {
    Path out = dir.resolve("local-options");
    assertRefused(map(LOCAL, aces(), out, "--parallelism", "0"), out,
        "ScanMatcher parallelism must be ≥ 1: 0");
    assertRefused(map(LOCAL, aces(), out, "--parallelism", "6", "--particles", "5"), out,
        "6 ScanMatcher tasks for 5 particles: every task needs at least one");
    assertRefused(map(LOCAL, aces(), out, "--step-timeout", "0"), out,
        "--step-timeout 0: at least 1 second");
    assertRefused(map(LOCAL, aces(), out, "--rate", "fast"), out,
        "--rate fast: expected one of lossless, realtime, max");
  }
}
