package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.KryoException;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import java.nio.charset.StandardCharsets;
import java.util.function.Supplier;
import org.stormslam.topology.messages.MessageChecks;

/**
 * Bounded reading of lengths and strings, so that a corrupt or hostile length prefix gives a
 * clear {@link KryoException} instead of a huge allocation.
 */
final class Limits {

  /** Largest collection or array any message may carry. */
  static final int MAX_ELEMENTS = 1_000_000;

  private Limits() {}

  static void writeLength(Output out, int length) {
    out.writeVarInt(length, true);
  }

  static int readLength(Input in, int max, String what) {
    int n = in.readVarInt(true);
    if (n < 0 || n > max) {
      throw new KryoException(what + ": length " + n + " outside [0, " + max + "]");
    }
    return n;
  }

  /** Sessions as length-prefixed ASCII, bounded by {@link MessageChecks#MAX_SESSION_LENGTH}. */
  static void writeSession(Output out, String session) {
    byte[] bytes = session.getBytes(StandardCharsets.US_ASCII);
    writeLength(out, bytes.length);
    out.writeBytes(bytes);
  }

  static String readSession(Input in) {
    int n = readLength(in, MessageChecks.MAX_SESSION_LENGTH, "session");
    return new String(in.readBytes(n), StandardCharsets.US_ASCII);
  }

  /** Builds a decoded value, turning its validation failure into a decoding failure. */
  static <T> T validated(String what, Supplier<T> constructor) {
    try {
      return constructor.get();
    } catch (IllegalArgumentException | NullPointerException e) {
      throw new KryoException("invalid " + what + ": " + e.getMessage(), e);
    }
  }
}
