package org.stormslam.core.testing;

import java.io.IOException;
import java.io.UncheckedIOException;
import java.nio.file.Files;
import java.nio.file.Path;

/**
 * One temporary file that a fuzz target rewrites with each input, for the readers that take a
 * path. One per test class; deleted when the JVM exits.
 */
public final class FuzzFile {

  private final Path path;

  public FuzzFile(String suffix) {
    try {
      path = Files.createTempFile("stormslam-fuzz-", suffix);
    } catch (IOException e) {
      throw new UncheckedIOException(e);
    }
    path.toFile().deleteOnExit();
  }

  /** The file, now holding exactly {@code bytes}. */
  public Path holding(byte[] bytes) {
    try {
      return Files.write(path, bytes);
    } catch (IOException e) {
      throw new UncheckedIOException(e);
    }
  }
}
