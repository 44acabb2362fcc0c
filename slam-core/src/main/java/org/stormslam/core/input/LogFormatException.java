package org.stormslam.core.input;

import java.io.IOException;
import java.nio.file.Path;

/**
 * An input file (laser log, trajectory, relations, map) that does not follow its format. The
 * message always starts with {@code file:line: } (or {@code file: } when no single line is to
 * blame), so that a user can jump straight to the problem.
 */
public class LogFormatException extends IOException {

  private static final long serialVersionUID = 1L;

  /** An error on one line (1-based). */
  public LogFormatException(Path file, int line, String reason) {
    super(file + ":" + line + ": " + reason);
  }

  /** An error about the file as a whole. */
  public LogFormatException(Path file, String reason) {
    super(file + ": " + reason);
  }
}
