package org.stormslam.cli;

import java.util.Set;
import org.stormslam.core.config.ConfigException;
import org.stormslam.core.input.LogFormatException;
import org.stormslam.core.wire.WireFormatException;
import picocli.CommandLine;

/**
 * Runs a command the way every stormslam command line does: a failure prints one line,
 * {@code stormslam: <what and why>}, never a stack trace; the exit status is 2 for usage and
 * input errors (bad options, parameters, input files, output folders), 1 for other failures.
 */
public final class CommandLines {

  /** The failures that are the user's input, not the program's. */
  private static final Set<Class<? extends Throwable>> USAGE_ERRORS = Set.of(UsageException.class,
      ConfigException.class, IllegalArgumentException.class, LogFormatException.class,
      WireFormatException.class);

  private CommandLines() {}

  /** Parses {@code args} into {@code command}, runs it and returns the exit status. */
  public static int execute(Object command, String... args) {
    CommandLine cli = new CommandLine(command);
    cli.setExecutionExceptionHandler((e, commandLine, parseResult) -> {
      commandLine.getErr().println("stormslam: " + describe(e));
      return isUsageError(e) ? 2 : 1;
    });
    return cli.execute(args);
  }

  static boolean isUsageError(Throwable e) {
    return USAGE_ERRORS.stream().anyMatch(type -> type.isInstance(e));
  }

  /** One line a person can act on: the exception's own message, not a stack trace. */
  static String describe(Throwable e) {
    String m = e.getMessage();
    return m == null || m.isBlank() ? e.getClass().getSimpleName() : m;
  }
}
