package org.stormslam.topology.messages;

/**
 * A participant that lost its state of session {@code session} (its worker JVM was restarted)
 * → dispatcher: take me in again. The dispatcher does so at the next complete checkpoint, with a
 * rewind to it that every participant restores from (no step is done again).
 *
 * @param participant who asks, for the log: {@code scanmatcher-T} or {@code mapbuilder}
 */
public record RejoinMessage(String session, String participant) implements SessionMessage {

  /** The map builder's name as a participant. */
  public static final String MAP_BUILDER = "mapbuilder";

  /** ScanMatcher task {@code t}'s name as a participant. */
  public static String scanMatcher(int t) {
    return "scanmatcher-" + t;
  }

  public RejoinMessage {
    MessageChecks.session(session);
    MessageChecks.session(participant); // the same short, safe alphabet
  }
}
