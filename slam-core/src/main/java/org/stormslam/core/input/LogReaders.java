package org.stormslam.core.input;

import java.io.IOException;
import java.io.InputStream;
import java.nio.ByteBuffer;
import java.nio.charset.CharacterCodingException;
import java.nio.charset.CodingErrorAction;
import java.nio.charset.StandardCharsets;
import java.nio.file.AccessDeniedException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.Arrays;
import java.util.List;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.wire.ScanFrame;
import org.stormslam.core.wire.WireScanFileReader;

/**
 * Recognises an input by its content rather than its name (the same logs travel as
 * {@code .clf}, {@code .log}, {@code .txt}) and reads the formats slam-core reads itself. The
 * rules are those of {@code docs/input-formats.md}; the gateway's {@code inputs.input_kind}
 * follows the same ones, and both pass {@code testdata/readers/formats.json}.
 *
 * <p>In order: a directory holding {@code metadata.yaml} is a ROS2 bag; a file starting with
 * the ROS1 ({@code #ROSBAG V2.0}), MCAP or SQLite magic is a bag; {@code SSLM} a wire-format
 * scan file; otherwise the first non-blank line decides — starting with {@code #} or with a
 * CARMEN message name ({@code FLASER}, {@code ODOM}, {@code PARAM}, {@code ROBOTLASER1}, ...)
 * means CARMEN, a first comma-separated field that is a number means Simbad CSV.
 */
public final class LogReaders {

  /** The formats {@link #detect} tells apart. */
  public enum Format {
    /** A ROS1 or ROS2 bag: slam-core does not read bags; the gateway converts them. */
    BAG,
    CARMEN,
    SIMBAD_CSV,
    /** The gateway's binary scan stream saved to a file; starts with {@link #WIRE_MAGIC}. */
    WIRE
  }

  /** The reason every unrecognised input gives. */
  public static final String NOT_AN_INPUT = "not a bag, CARMEN log, Simbad CSV or wire file";

  private static final byte[] WIRE_MAGIC = "SSLM".getBytes(StandardCharsets.US_ASCII);
  private static final List<byte[]> BAG_MAGICS = List.of(
      "#ROSBAG V2.0".getBytes(StandardCharsets.US_ASCII),
      new byte[] {(byte) 0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'},
      "SQLite format 3\0".getBytes(StandardCharsets.US_ASCII));
  /** Detection reads no further than this; any valid first line is far shorter. */
  private static final int HEAD_BYTES = 1 << 20;

  private LogReaders() {}

  /** The readings of a CARMEN log, Simbad CSV or wire file; a bag is an error here. */
  public static List<LaserReading> read(Path file) throws IOException {
    return switch (detect(file)) {
      case CARMEN -> CarmenLogReader.read(file);
      case SIMBAD_CSV -> SimbadCsvReader.read(file);
      case WIRE -> WireScanFileReader.read(file).stream().map(ScanFrame::reading).toList();
      case BAG -> throw new LogFormatException(file,
          "a ROS bag: convert it first (./stormslam convert BAG FILE.bin)");
    };
  }

  /**
   * The format of {@code file}, or a {@link LogFormatException} naming the file and the reason:
   * {@code no such file}, {@code is a directory}, {@link #NOT_AN_INPUT} (with the line that
   * decided, for text).
   */
  public static Format detect(Path file) throws IOException {
    if (Files.isDirectory(file)) {
      if (Files.isRegularFile(file.resolve("metadata.yaml"))) {
        return Format.BAG;
      }
      throw new LogFormatException(file, "is a directory (and not a ROS2 bag: no metadata.yaml)");
    }
    if (!Files.exists(file)) {
      throw new LogFormatException(file, "no such file");
    }
    byte[] head;
    try (InputStream in = Files.newInputStream(file)) {
      head = in.readNBytes(HEAD_BYTES);
    } catch (AccessDeniedException e) {
      throw new LogFormatException(file, "cannot be read (permission denied)");
    }
    for (byte[] magic : BAG_MAGICS) {
      if (startsWith(head, magic)) {
        return Format.BAG;
      }
    }
    if (startsWith(head, WIRE_MAGIC)) {
      return Format.WIRE;
    }
    return textFormat(file, head);
  }

  /** CARMEN or Simbad by the first non-blank line (lines end at LF, CR LF or CR). */
  private static Format textFormat(Path file, byte[] head) throws LogFormatException {
    int lineNumber = 0;
    for (int start = 0; start < head.length; ) {
      int end = start;
      while (end < head.length && head[end] != '\n' && head[end] != '\r') {
        end++;
      }
      lineNumber++;
      String line = utf8(file, lineNumber, Arrays.copyOfRange(head, start, end));
      String[] fields = LineInput.splitOnBlanks(line);
      if (fields.length > 0) {
        if (fields[0].startsWith("#") || CarmenLogReader.isMessageName(fields[0])) {
          return Format.CARMEN;
        }
        String first = line.split(",", 2)[0].strip();
        if (LineInput.isNumber(first)) {
          return Format.SIMBAD_CSV;
        }
        throw new LogFormatException(file, lineNumber, NOT_AN_INPUT + " ('" + first
            + "' is neither a CARMEN message name nor a number)");
      }
      start = end + (end + 1 < head.length && head[end] == '\r' && head[end + 1] == '\n' ? 2 : 1);
    }
    throw new LogFormatException(file, "empty file: " + NOT_AN_INPUT);
  }

  private static String utf8(Path file, int lineNumber, byte[] line) throws LogFormatException {
    try {
      return StandardCharsets.UTF_8.newDecoder()
          .onMalformedInput(CodingErrorAction.REPORT)
          .onUnmappableCharacter(CodingErrorAction.REPORT)
          .decode(ByteBuffer.wrap(line)).toString();
    } catch (CharacterCodingException e) {
      throw new LogFormatException(file, lineNumber, NOT_AN_INPUT + " (not UTF-8 text)");
    }
  }

  private static boolean startsWith(byte[] head, byte[] magic) {
    return head.length >= magic.length
        && Arrays.equals(head, 0, magic.length, magic, 0, magic.length);
  }
}
