package org.stormslam.core.wire;

/** A message of the wire format; every one belongs to a session. */
public sealed interface WireMessage permits ScanFrame, PoseReply, MapReply, TrajectoryReply, MapChanges,
    MapAck, ScanRefusal {

  String session();

  /** Checks a session id or timing name: 1 to {@code limit} bytes of UTF-8. */
  static void checkName(String what, String text, int limit) {
    int bytes = text.getBytes(java.nio.charset.StandardCharsets.UTF_8).length;
    if (bytes < 1 || bytes > limit) {
      throw new IllegalArgumentException(what + " has " + bytes + " bytes, allowed 1.." + limit);
    }
  }

  static void checkCounter(String what, long value) {
    if (value < 0) {
      throw new IllegalArgumentException(what + " is at least 2^63");
    }
  }
}
