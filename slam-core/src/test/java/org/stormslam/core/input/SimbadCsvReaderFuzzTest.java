package org.stormslam.core.input;

import com.code_intelligence.jazzer.junit.FuzzTest;
import java.io.IOException;
import java.nio.file.Path;
import org.junit.jupiter.api.Timeout;
import org.stormslam.core.testing.FuzzFile;

/**
 * Fuzz target of the Simbad CSV reader (corpus: the Simbad files of testdata/readers, copied
 * beside this class by the build): any file is either read or refused with a
 * {@link LogFormatException} that names the file.
 */
@Timeout(60)
class SimbadCsvReaderFuzzTest {

  private static final FuzzFile FILE = new FuzzFile(".txt");

  @FuzzTest
  void anyCsv(byte[] bytes) throws IOException {
    Path file = FILE.holding(bytes);
    try {
      SimbadCsvReader.read(file);
    } catch (LogFormatException refused) {
      LogReadersFuzzTest.assertNamesTheFile(file, refused.getMessage(), refused);
    }
  }
}
