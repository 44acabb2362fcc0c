package org.stormslam.cli;

import picocli.CommandLine.Command;

/** The Java side of the {@code ./stormslam} launcher for the serial core. */
@Command(
    name = "stormslam",
    mixinStandardHelpOptions = true,
    version = "stormslam 0.1.0",
    description = "GMapping-style particle-filter SLAM (serial core).",
    subcommands = {MapCommand.class, EvalCommand.class, ParamsCommand.class})
public final class Main {

  public static void main(String[] args) {
    System.exit(run(args));
  }

  /** Runs a command line and returns its exit code (0 ok, 1 failure, 2 usage or input error). */
  public static int run(String... args) {
    return CommandLines.execute(new Main(), args);
  }
}
