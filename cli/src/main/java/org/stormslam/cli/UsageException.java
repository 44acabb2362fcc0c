package org.stormslam.cli;

/**
 * Something the user gave cannot be used — an input, an output folder, an option — with the
 * message to show them ({@code file: reason}). The command exits with status 2.
 */
public final class UsageException extends RuntimeException {

  private static final long serialVersionUID = 1L;

  public UsageException(String message) {
    super(message);
  }
}
