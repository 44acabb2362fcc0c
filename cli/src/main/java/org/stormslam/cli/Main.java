package org.stormslam.cli;

import picocli.CommandLine;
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

  /** Runs a command line and returns its exit code (0 ok, 1 failure, 2 usage). */
  public static int run(String... args) {
    CommandLine cli = new CommandLine(new Main());
    cli.setExecutionExceptionHandler(
        (e, commandLine, parseResult) -> {
          commandLine.getErr().println("stormslam: " + describe(e));
          return 1;
        });
    return cli.execute(args);
  }

  /** One line a person can act on: the exception's own message, not a stack trace. */
  static String describe(Throwable e) {
    String m = e.getMessage();
    return m == null || m.isBlank() ? e.getClass().getSimpleName() : m;
  }
}
