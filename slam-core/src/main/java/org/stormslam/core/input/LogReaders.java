package org.stormslam.core.input;

import java.io.IOException;
import java.io.InputStream;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.Arrays;
import java.util.List;
import org.stormslam.core.wire.ScanFrame;
import org.stormslam.core.wire.WireScanFileReader;
import org.stormslam.core.sensor.LaserReading;

/**
 * Reads a laser log of any supported format, recognised by its content rather than its name
 * (the same logs travel as {@code .clf}, {@code .log}, {@code .txt}).
 *
 * <p>Recognition, in order: a file starting with the magic bytes {@code SSLM} is a wire-format
 * scan file; otherwise the first non-blank line decides — starting with {@code #} or with a
 * CARMEN message name ({@code FLASER}, {@code ODOM}, {@code PARAM}, {@code ROBOTLASER1}, ...)
 * means CARMEN, a first comma-separated field that is a number means Simbad CSV.
 */
public final class LogReaders {

  /** The formats {@link #detect} tells apart. */
  public enum Format {
    CARMEN,
    SIMBAD_CSV,
    /** The gateway's binary scan stream saved to a file; starts with {@link #WIRE_MAGIC}. */
    WIRE
  }

  private static final byte[] WIRE_MAGIC = "SSLM".getBytes(StandardCharsets.US_ASCII);

  private LogReaders() {}

  public static List<LaserReading> read(Path file) throws IOException {
    return switch (detect(file)) {
      case CARMEN -> CarmenLogReader.read(file);
      case SIMBAD_CSV -> SimbadCsvReader.read(file);
      case WIRE -> WireScanFileReader.read(file).stream().map(ScanFrame::reading).toList();
    };
  }

  public static Format detect(Path file) throws IOException {
    try (InputStream in = Files.newInputStream(file)) {
      if (Arrays.equals(in.readNBytes(WIRE_MAGIC.length), WIRE_MAGIC)) {
        return Format.WIRE;
      }
    }
    try (LineInput in = LineInput.open(file)) {
      for (String line = in.nextLine(); line != null; line = in.nextLine()) {
        String[] fields = LineInput.splitOnBlanks(line);
        if (fields.length == 0) {
          continue;
        }
        if (fields[0].startsWith("#") || CarmenLogReader.isMessageName(fields[0])) {
          return Format.CARMEN;
        }
        String first = line.split(",", 2)[0].strip();
        try {
          in.parseDouble(first, "first field");
          return Format.SIMBAD_CSV;
        } catch (LogFormatException e) {
          throw in.error("unknown log format: '" + first
              + "' is neither a CARMEN message name nor a number of a Simbad CSV line");
        }
      }
    }
    throw new LogFormatException(file, "empty log: no line to recognise its format by");
  }
}
