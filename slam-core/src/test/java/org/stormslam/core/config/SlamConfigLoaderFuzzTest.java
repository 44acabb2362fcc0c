package org.stormslam.core.config;

import com.code_intelligence.jazzer.junit.FuzzTest;
import java.nio.file.Path;
import org.junit.jupiter.api.Timeout;
import org.stormslam.core.testing.FuzzFile;

/**
 * Fuzz target of the YAML configuration loader (corpus: the shipped config/*.yaml, copied beside
 * this class by the build): any file either loads to a validated configuration or is refused
 * with a {@link ConfigException} that names the file.
 */
@Timeout(60)
class SlamConfigLoaderFuzzTest {

  private static final FuzzFile FILE = new FuzzFile(".yaml");

  @FuzzTest
  void anyYaml(byte[] bytes) {
    Path file = FILE.holding(bytes);
    try {
      SlamConfigLoader.load(file);
    } catch (ConfigException refused) {
      if (!refused.getMessage().startsWith(file + ": ")) {
        throw new AssertionError("the refusal does not start with the file: "
            + refused.getMessage(), refused);
      }
    }
  }
}
