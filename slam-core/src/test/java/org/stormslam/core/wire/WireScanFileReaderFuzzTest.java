package org.stormslam.core.wire;

import com.code_intelligence.jazzer.junit.FuzzTest;
import java.io.IOException;
import org.junit.jupiter.api.Timeout;
import org.stormslam.core.testing.FuzzFile;

/**
 * Fuzz target of the wire-format scan file reader (corpus: testdata/wire/*.bin and the first
 * frames of testdata/readers/aces_300.bin, copied beside this class by the build): any file is
 * either read or refused with a {@link WireFormatException} naming the file and the offset.
 */
@Timeout(60)
class WireScanFileReaderFuzzTest {

  private static final FuzzFile FILE = new FuzzFile(".bin");

  @FuzzTest
  void anyScanFile(byte[] bytes) throws IOException {
    try {
      WireScanFileReader.read(FILE.holding(bytes));
    } catch (WireFormatException refused) {
      if (!refused.getMessage().contains(" at byte ")) {
        throw new AssertionError("no offset in: " + refused.getMessage(), refused);
      }
    }
  }
}
