package org.stormslam.core.bench;

import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.List;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.config.SlamConfigLoader;
import org.stormslam.core.input.LogReaders;
import org.stormslam.core.sensor.LaserReading;

/**
 * The recordings and configurations of the benchmarks: the paper's runs (ACES, 180 beams; Simbad,
 * 640 beams) with the paper's map sizes. Data comes from {@code -Dstormslam.data=DIR} or
 * {@code <repo>/../shared/data}; the repository root from {@code -Dstormslam.root} (the bench
 * script sets both).
 */
final class BenchData {

  private BenchData() {}

  static Path root() {
    return Path.of(System.getProperty("stormslam.root", ".")).toAbsolutePath().normalize();
  }

  static Path data() {
    String d = System.getProperty("stormslam.data");
    return d != null ? Path.of(d) : root().resolveSibling("shared").resolve("data");
  }

  /** "aces" (the full ACES log), "aces300" (the shipped excerpt) or "simbad". */
  static List<LaserReading> readings(String dataset) throws IOException {
    Path file =
        switch (dataset) {
          case "aces" -> data().resolve("freiburg/aces.clf");
          case "aces300" -> root().resolve("data/aces_300.clf");
          case "simbad" -> data().resolve("simbad/simbad_1.txt");
          default -> throw new IllegalArgumentException("unknown dataset " + dataset);
        };
    if (!Files.isRegularFile(file)) {
      throw new IOException(file + " not found (set -Dstormslam.data)");
    }
    return LogReaders.read(file);
  }

  /** The paper's configuration of a dataset ("ros" = the ROS defaults). */
  static SlamConfig config(String name) {
    return switch (name) {
      case "ros" -> SlamConfig.defaults();
      case "aces", "aces300" -> SlamConfigLoader.load(root().resolve("config/paper-aces.yaml"));
      case "simbad" -> SlamConfigLoader.load(root().resolve("config/paper-simbad.yaml"));
      default -> throw new IllegalArgumentException("unknown config " + name);
    };
  }

  /** The paper's timing setting: every reading processed. */
  static SlamConfig everyReading(SlamConfig c) {
    return c.with(Parameter.linearUpdate, 0).with(Parameter.angularUpdate, 0);
  }
}
