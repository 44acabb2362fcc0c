package org.stormslam.core.input;

import com.code_intelligence.jazzer.junit.FuzzTest;
import java.io.IOException;
import java.nio.file.Path;
import org.junit.jupiter.api.Timeout;
import org.stormslam.core.testing.FuzzFile;

/**
 * Fuzz target of the CARMEN reader (corpus: the CARMEN files of testdata/readers, copied beside
 * this class by the build, and the head of data/aces_300.clf): any file is either read or
 * refused with a {@link LogFormatException} that names the file.
 */
@Timeout(60)
class CarmenLogReaderFuzzTest {

  private static final FuzzFile FILE = new FuzzFile(".clf");

  @FuzzTest
  void anyLog(byte[] bytes) throws IOException {
    Path file = FILE.holding(bytes);
    try {
      CarmenLogReader.parse(file);
    } catch (LogFormatException refused) {
      LogReadersFuzzTest.assertNamesTheFile(file, refused.getMessage(), refused);
    }
  }
}
