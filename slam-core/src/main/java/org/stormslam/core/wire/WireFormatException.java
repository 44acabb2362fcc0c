package org.stormslam.core.wire;

import java.io.IOException;

/** A frame that is not valid stormslam wire format: a {@link Kind} and a reason. */
public final class WireFormatException extends IOException {

  /** Why a frame was refused; {@link #wireName()} is the name used in docs and test vectors. */
  public enum Kind {
    TRUNCATED,
    OVERSIZED,
    BAD_MAGIC,
    UNKNOWN_VERSION,
    UNKNOWN_TYPE,
    INCONSISTENT_BEAM_COUNT,
    INCONSISTENT_CELL_COUNT,
    INCONSISTENT_POSE_COUNT,
    BAD_UTF8,
    TRAILING_BYTES,
    INVALID_VALUE;

    public String wireName() {
      return name().toLowerCase(java.util.Locale.ROOT);
    }
  }

  private final Kind kind;
  private final String reason;

  public WireFormatException(Kind kind, String reason) {
    super(kind.wireName() + ": " + reason);
    this.kind = kind;
    this.reason = reason;
  }

  /** The explanation without the kind prefix. */
  public String reason() {
    return reason;
  }

  public Kind kind() {
    return kind;
  }
}
