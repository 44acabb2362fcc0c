package org.stormslam.core.input;

import com.code_intelligence.jazzer.junit.FuzzTest;
import java.io.IOException;
import java.nio.file.Path;
import org.junit.jupiter.api.Timeout;
import org.stormslam.core.testing.FuzzFile;
import org.stormslam.core.wire.WireFormatException;

/**
 * Fuzz targets of the text readers and of reading by content (corpus: every file of
 * testdata/readers, copied beside this class by the build, the head of data/aces_300.clf and the
 * regression inputs of earlier findings): whatever a file holds, it is read, or refused with a
 * {@link LogFormatException} (a CARMEN or Simbad line, a bag, nothing recognisable) or a
 * {@link WireFormatException} (a wire file), either naming the file.
 */
@Timeout(60)
class LogReadersFuzzTest {

  private static final FuzzFile FILE = new FuzzFile(".input");

  @FuzzTest
  void anyCarmenLog(byte[] bytes) throws IOException {
    readOrRefuse(bytes, CarmenLogReader::parse);
  }

  @FuzzTest
  void anySimbadCsv(byte[] bytes) throws IOException {
    readOrRefuse(bytes, SimbadCsvReader::read);
  }

  /** Recognised as the format it is, then read as that format. */
  @FuzzTest
  void anyInput(byte[] bytes) throws IOException {
    readOrRefuse(bytes, LogReaders::read);
  }

  private interface Reader {
    Object read(Path file) throws IOException;
  }

  private static void readOrRefuse(byte[] bytes, Reader reader) throws IOException {
    Path file = FILE.holding(bytes);
    try {
      reader.read(file);
    } catch (LogFormatException refused) {
      assertNamesTheFile(file, refused.getMessage(), refused);
    } catch (WireFormatException refused) {
      // "kind: file: frame at byte N: reason"
      assertNamesTheFile(file, refused.reason(), refused);
    }
  }

  /** The documented form of a refusal: {@code file: reason} or {@code file:line: reason}. */
  private static void assertNamesTheFile(Path file, String message, IOException refused) {
    if (!message.startsWith(file + ":")) {
      throw new AssertionError("the refusal does not start with the file: " + message, refused);
    }
  }
}
