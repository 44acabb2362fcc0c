package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.KryoException;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import java.nio.ByteBuffer;
import java.nio.charset.CharacterCodingException;
import java.nio.charset.StandardCharsets;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.List;
import java.util.function.Supplier;
import org.stormslam.core.wire.PoseReply.Timing;
import org.stormslam.core.wire.WireFormat;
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

  private static String utf8(byte[] bytes, String what) {
    try {
      return StandardCharsets.UTF_8.newDecoder().decode(ByteBuffer.wrap(bytes)).toString();
    } catch (CharacterCodingException e) {
      throw new KryoException(what + " is not UTF-8");
    }
  }

  /** Builds a decoded value, turning its validation failure into a decoding failure. */
  static <T> T validated(String what, Supplier<T> constructor) {
    try {
      return constructor.get();
    } catch (IllegalArgumentException | NullPointerException e) {
      throw new KryoException("invalid " + what + ": " + e.getMessage(), e);
    }
  }

  /** Patch ids as a sorted copy, delta-coded: ids of one task's namespace are close together. */
  static void writeIds(Output out, long[] ids) {
    long[] sorted = ids.clone();
    Arrays.sort(sorted);
    writeLength(out, sorted.length);
    long previous = 0;
    for (long id : sorted) {
      out.writeVarLong(id - previous, true);
      previous = id;
    }
  }

  /** Ids written by {@link #writeIds}: ascending, non-negative. */
  static long[] readIds(Input in, String what) {
    int n = readLength(in, MAX_ELEMENTS, what);
    long[] ids = new long[Math.min(n, 4096)];
    long previous = 0;
    for (int k = 0; k < n; k++) {
      long delta = in.readVarLong(true);
      if (delta < 0 || (k > 0 && delta == 0) || previous + delta < previous) {
        throw new KryoException(what + ": ids must be distinct and ascending");
      }
      previous += delta;
      if (k == ids.length) {
        ids = Arrays.copyOf(ids, Math.min(n, 2 * ids.length));
      }
      ids[k] = previous;
    }
    return ids;
  }

  /**
   * Timing names as length-prefixed UTF-8, bounded like the wire format's: Kryo's own strings
   * trust their length (a hostile one was a StringIndexOutOfBoundsException; found by
   * SlamKryoFuzzTest).
   */
  static void writeTimings(Output out, List<Timing> timings) {
    writeLength(out, timings.size());
    for (Timing t : timings) {
      byte[] name = t.name().getBytes(StandardCharsets.UTF_8);
      writeLength(out, name.length);
      out.writeBytes(name);
      out.writeDouble(t.millis());
    }
  }

  static List<Timing> readTimings(Input in) {
    int n = readLength(in, WireFormat.MAX_TIMINGS, "timings");
    List<Timing> timings = new ArrayList<>(n);
    for (int k = 0; k < n; k++) {
      String name = utf8(in.readBytes(readLength(in, WireFormat.MAX_TIMING_NAME_BYTES,
          "timing name")), "timing name");
      double millis = in.readDouble();
      timings.add(validated("timing", () -> new Timing(name, millis)));
    }
    return timings;
  }
}
