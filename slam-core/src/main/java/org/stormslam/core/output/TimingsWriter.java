package org.stormslam.core.output;

import java.io.BufferedWriter;
import java.io.IOException;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.Locale;
import org.stormslam.core.filter.StepReport;

/**
 * Streams {@link StepReport}s to {@code timings.csv} as the run goes, one row per processed
 * reading under a header row, so that a run stopped early still leaves its timings. Times in
 * milliseconds with 3 decimals, stamps with 6, {@code resampled} as {@code true}/{@code false}.
 */
public final class TimingsWriter implements AutoCloseable {

  public static final String HEADER = "reading,stamp,total_ms,score_evaluations,scan_match_ms,"
      + "map_update_ms,resample_ms,resampled,neff";

  private final BufferedWriter out;

  private TimingsWriter(BufferedWriter out) {
    this.out = out;
  }

  /** Creates (or truncates) {@code file} and writes the header row. */
  public static TimingsWriter open(Path file) throws IOException {
    BufferedWriter out = Files.newBufferedWriter(file, StandardCharsets.UTF_8);
    try {
      out.write(HEADER);
      out.write('\n');
    } catch (IOException e) {
      out.close();
      throw e;
    }
    return new TimingsWriter(out);
  }

  public void append(StepReport r) throws IOException {
    out.write(row(r));
    out.write('\n');
  }

  static String row(StepReport r) {
    return String.format(Locale.ROOT, "%d,%.6f,%.3f,%d,%.3f,%.3f,%.3f,%b,%.3f",
        r.readingIndex(), r.stamp(), r.totalMs(), r.scoreEvaluations(), r.scanMatchMs(),
        r.mapUpdateMs(), r.resampleMs(), r.resampled(), r.neff());
  }

  @Override
  public void close() throws IOException {
    out.close();
  }
}
