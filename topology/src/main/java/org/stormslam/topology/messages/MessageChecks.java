package org.stormslam.topology.messages;

import java.util.regex.Pattern;

/**
 * Validation shared by the topology's messages. A session names broker exchanges and queues,
 * so it is restricted to a short, safe alphabet.
 */
public final class MessageChecks {

  /** Longest session name accepted. */
  public static final int MAX_SESSION_LENGTH = 64;

  private static final Pattern SESSION = Pattern.compile("[A-Za-z0-9_-]{1," + MAX_SESSION_LENGTH + "}");

  private MessageChecks() {}

  public static String session(String session) {
    if (session == null || !SESSION.matcher(session).matches()) {
      throw new IllegalArgumentException(
          "session must be 1-" + MAX_SESSION_LENGTH + " characters of [A-Za-z0-9_-]: " + session);
    }
    return session;
  }

  public static long step(long step) {
    if (step < 0) {
      throw new IllegalArgumentException("negative step: " + step);
    }
    return step;
  }

  public static int nonNegative(int value, String what) {
    if (value < 0) {
      throw new IllegalArgumentException("negative " + what + ": " + value);
    }
    return value;
  }

  /** A measured duration in milliseconds: finite and not negative. */
  public static double duration(double ms, String what) {
    if (!(ms >= 0) || Double.isInfinite(ms)) {
      throw new IllegalArgumentException(what + " must be finite and ≥ 0: " + ms);
    }
    return ms;
  }
}
