package org.stormslam.cli;

import java.io.IOException;
import java.nio.file.FileSystemException;
import java.nio.file.Files;
import java.nio.file.Path;

/** The output folder of a run, checked before any work starts. */
public final class OutputDir {

  private OutputDir() {}

  /**
   * Creates {@code dir} if needed and makes sure a file can be written there; a
   * {@link UsageException} naming the folder and the reason otherwise.
   */
  public static Path prepare(Path dir) {
    if (Files.exists(dir) && !Files.isDirectory(dir)) {
      throw new UsageException(dir + ": exists and is not a directory (--out needs a folder)");
    }
    try {
      Files.createDirectories(dir);
      Files.delete(Files.createTempFile(dir, ".write-test", ""));
    } catch (FileSystemException e) {
      throw new UsageException(dir + ": cannot write there (" + reason(e) + ")");
    } catch (IOException e) {
      throw new UsageException(dir + ": cannot write there (" + e.getMessage() + ")");
    }
    return dir;
  }

  /** The system's reason, or the kind of failure when it gives none (e.g. a file in the way). */
  private static String reason(FileSystemException e) {
    if (e.getReason() != null) {
      return e.getReason().toLowerCase(java.util.Locale.ROOT);
    }
    String kind = e.getClass().getSimpleName().replace("Exception", "");
    return kind.replaceAll("(?<=[a-z])(?=[A-Z])", " ").toLowerCase(java.util.Locale.ROOT) + ": "
        + e.getFile();
  }
}
