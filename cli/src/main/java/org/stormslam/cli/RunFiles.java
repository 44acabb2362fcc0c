package org.stormslam.cli;

import java.nio.file.Path;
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

  public Path input() {
    return input;
  }

  public Path out() {
    return out;
  }

  public boolean progress() {
    return !noProgress;
  }
}
