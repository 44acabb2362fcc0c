package org.stormslam.core.testing;

import static org.junit.jupiter.api.Assumptions.assumeTrue;

import java.io.IOException;
import java.io.UncheckedIOException;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;

/** Where the tests find the repository's shipped data, and tiny inline files. */
public final class TestData {

  private TestData() {}

  /** The repository root: the first folder, walking up from here, holding data/aces_300.clf. */
  public static Path repoRoot() {
    for (Path p = Path.of("").toAbsolutePath(); p != null; p = p.getParent()) {
      if (Files.isRegularFile(p.resolve("data/aces_300.clf"))) {
        return p;
      }
    }
    throw new IllegalStateException(
        "no data/aces_300.clf above " + Path.of("").toAbsolutePath());
  }

  public static Path shipped(String name) {
    return repoRoot().resolve("data").resolve(name);
  }

  /**
   * A file of the shared, not shipped, data set ({@code /work/shared/data} or
   * {@code <repo>/../shared/data}); the calling test is skipped when it is absent.
   */
  public static Path sharedOrSkip(String relative) {
    Path[] bases = {repoRoot().resolveSibling("shared/data"), Path.of("/work/shared/data")};
    for (Path base : bases) {
      Path p = base.resolve(relative);
      if (Files.isRegularFile(p)) {
        return p;
      }
    }
    assumeTrue(false, "shared data " + relative + " not present");
    throw new AssertionError("unreachable");
  }

  /** Writes {@code text} (UTF-8) to {@code dir/name} and returns the path. */
  public static Path write(Path dir, String name, String text) {
    try {
      return Files.writeString(dir.resolve(name), text, StandardCharsets.UTF_8);
    } catch (IOException e) {
      throw new UncheckedIOException(e);
    }
  }
}
