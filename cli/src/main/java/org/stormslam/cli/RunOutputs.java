package org.stormslam.cli;

import java.io.IOException;
import java.io.UncheckedIOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.List;
import java.util.Optional;
import java.util.StringJoiner;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.StepReport;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.output.CarmenLogWriter;
import org.stormslam.core.output.MapWriter;
import org.stormslam.core.output.TimingsWriter;
import org.stormslam.core.output.TrajectoryWriter;
import org.stormslam.core.map.OccupancyMap;
import org.stormslam.core.sensor.LaserReading;

/**
 * The files a mapping run leaves in its output folder: {@code timings.csv} (streamed, a row per
 * processed reading), then {@code map.pgm}/{@code map.yaml}/{@code map.png},
 * {@code trajectory.tum} (a pose for every reading), {@code trajectory.clf} (the corrected
 * CARMEN log, when the input's laser can be written as FLASER) and {@code config.yaml} (the
 * parameters the run used).
 */
public final class RunOutputs {

  private final Path dir;
  private final List<LaserReading> readings;
  private final TimingsWriter timings;

  RunOutputs(Path dir, List<LaserReading> readings) throws IOException {
    this.dir = dir;
    this.readings = readings;
    this.timings = TimingsWriter.open(dir.resolve("timings.csv"));
  }

  void timing(StepReport report) {
    try {
      timings.append(report);
    } catch (IOException e) {
      throw new UncheckedIOException(e);
    }
  }

  /** Writes the rest; returns why {@code trajectory.clf} was not written, if it was not. */
  Optional<String> finish(List<StampedPose> trajectory, OccupancyMap map, SlamConfig config)
      throws IOException {
    timings.close();
    MapWriter.write(map, dir, "map");
    TrajectoryWriter.writeTum(trajectory, dir.resolve("trajectory.tum"));
    Optional<String> notFlaser = writeCorrectedLog(readings, trajectory, dir);
    writeConfig(config, dir);
    return notFlaser;
  }

  /**
   * {@code trajectory.clf}: the input as a CARMEN log with corrected poses; returns why it was
   * not written when the input's laser cannot be expressed as FLASER (e.g. Simbad's 640 beams;
   * the TUM file remains).
   */
  public static Optional<String> writeCorrectedLog(List<LaserReading> readings,
      List<StampedPose> trajectory, Path dir) throws IOException {
    Optional<String> notFlaser = CarmenLogWriter.whyNotFlaser(readings);
    Path clf = dir.resolve("trajectory.clf");
    if (notFlaser.isEmpty()) {
      CarmenLogWriter.writeCorrected(readings, trajectory, clf);
    } else {
      Files.deleteIfExists(clf); // an earlier run's would not belong to these outputs
    }
    return notFlaser.map(why -> why + "; trajectory.tum has the corrected poses");
  }

  /** {@code config.yaml}: the parameters a run used. */
  public static void writeConfig(SlamConfig config, Path dir) throws IOException {
    StringJoiner yaml = new StringJoiner("\n", "", "\n");
    yaml.add("# parameters of this run");
    config.asMap().forEach(
        (p, v) -> yaml.add(p.name() + ": " + (Double.isNaN(v) ? "null" : p.format(v))));
    Files.writeString(dir.resolve("config.yaml"), yaml.toString());
  }
}
