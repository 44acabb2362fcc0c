package org.stormslam.core.input;

import com.code_intelligence.jazzer.junit.FuzzTest;
import java.io.IOException;
import java.nio.file.Path;
import org.junit.jupiter.api.Timeout;
import org.stormslam.core.testing.FuzzFile;
import org.stormslam.core.wire.WireFormatException;

/**
 * Fuzz target of format recognition and reading by content (corpus: every file of
 * testdata/readers, copied beside this class by the build): whatever a file holds, it is read as
 * the format it is recognised as, or refused with a {@link LogFormatException} (text, bags,
 * nothing recognisable) or a {@link WireFormatException} (a wire file), either naming the file.
 */
@Timeout(60)
class LogReadersFuzzTest {

  private static final FuzzFile FILE = new FuzzFile(".input");

  @FuzzTest
  void anyInput(byte[] bytes) throws IOException {
    Path file = FILE.holding(bytes);
    try {
      LogReaders.read(file);
    } catch (LogFormatException refused) {
      assertNamesTheFile(file, refused.getMessage(), refused);
    } catch (WireFormatException refused) {
      // "kind: file: frame at byte N: reason"
      assertNamesTheFile(file, refused.reason(), refused);
    }
  }

  /** The documented form of a refusal: {@code file: reason} or {@code file:line: reason}. */
  static void assertNamesTheFile(Path file, String message, IOException refused) {
    if (!message.startsWith(file + ":")) {
      throw new AssertionError("the refusal does not start with the file: " + message, refused);
    }
  }
}
