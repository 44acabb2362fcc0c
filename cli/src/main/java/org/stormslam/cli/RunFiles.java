package org.stormslam.cli;

import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import org.stormslam.core.output.TrajectoryOverlay;
import picocli.CommandLine.Option;
import picocli.CommandLine.Parameters;

/** What a {@code map} run reads and writes, declared once for every mode (serial, local). */
public final class RunFiles {

  @Parameters(index = "0", paramLabel = "INPUT",
      description = "ROS1/ROS2 bag, CARMEN log, Simbad CSV or wire scan file"
          + " (recognised by content)")
  Path input;

  @Option(names = "--out", paramLabel = "DIR", defaultValue = "out",
      description = "output folder (default: ${DEFAULT-VALUE})")
  Path out;

  @Option(names = "--no-progress", description = "no progress bar")
  boolean noProgress;

  @Option(names = "--draw-trajectory", description = "draw the trajectory over map.png")
  boolean drawTrajectory;

  public Path input() {
    return input;
  }

  public Path out() {
    return out;
  }

  public boolean progress() {
    return !noProgress;
  }

  /** Redraws map.png with the trajectory over it, when asked (map.pgm stays as it is). */
  public void drawTrajectoryIfAsked() throws IOException {
    if (drawTrajectory && Files.exists(out.resolve("map.yaml"))) {
      TrajectoryOverlay.draw(out);
    }
  }
}
