package org.stormslam.core.wire;

import java.nio.charset.StandardCharsets;

/**
 * Cloud to gateway (version 2): the scan with {@code sequence} breaks a per-session limit and is
 * not taken; it stands in for the scan's pose reply. {@code detail} explains it to a person.
 */
public record ScanRefusal(String session, long sequence, Reason reason, String detail)
    implements WireMessage {

  /** Why a scan is refused; {@code code} is its wire value, {@code wireName} the spec's name. */
  public enum Reason {
    /** The scan's beam count is not the session's (its first scan's). */
    BEAM_COUNT(1, "beam_count"),
    /** Its odometry lies outside the map's extent ({@code maxMapExtent}). */
    MAP_EXTENT(2, "map_extent"),
    /** The session sends scans faster than the topology's per-session limit. */
    SCAN_RATE(3, "scan_rate");

    private final int code;
    private final String wireName;

    Reason(int code, String wireName) {
      this.code = code;
      this.wireName = wireName;
    }

    public int code() {
      return code;
    }

    public String wireName() {
      return wireName;
    }

    /** The reason of wire value {@code code}; an unknown one is an IllegalArgumentException. */
    public static Reason of(int code) {
      for (Reason r : values()) {
        if (r.code == code) {
          return r;
        }
      }
      throw new IllegalArgumentException("refusal reason " + code);
    }
  }

  public ScanRefusal {
    WireMessage.checkName("session", session, WireFormat.MAX_SESSION_BYTES);
    WireMessage.checkCounter("sequence", sequence);
    if (reason == null) {
      throw new IllegalArgumentException("refusal without a reason");
    }
    WireMessage.checkName("refusal detail", detail, WireFormat.MAX_REFUSAL_DETAIL_BYTES);
    if (detail.chars().anyMatch(ScanRefusal::isControl)) {
      // the gateway prints the detail: no cursor moves, no forged log lines
      throw new IllegalArgumentException("refusal detail has a control character");
    }
  }

  /**
   * A refusal whose detail is {@code text} made fit: control characters written as spaces, cut
   * at a character boundary to the detail's limit (an empty text becomes the reason's name).
   */
  public static ScanRefusal of(String session, long sequence, Reason reason, String text) {
    StringBuilder fit = new StringBuilder();
    int bytes = 0;
    for (int i = 0; i < text.length(); ) {
      int c = text.codePointAt(i);
      int n = new String(Character.toChars(c)).getBytes(StandardCharsets.UTF_8).length;
      if (bytes + n > WireFormat.MAX_REFUSAL_DETAIL_BYTES) {
        break;
      }
      fit.appendCodePoint(isControl(c) ? ' ' : c);
      bytes += n;
      i += Character.charCount(c);
    }
    return new ScanRefusal(session, sequence, reason,
        fit.isEmpty() ? reason.wireName() : fit.toString());
  }

  /** C0, DEL and C1: a C1 CSI (U+009B) moves a terminal's cursor as ESC [ does. */
  private static boolean isControl(int c) {
    return c < 0x20 || (c >= 0x7F && c <= 0x9F);
  }
}
