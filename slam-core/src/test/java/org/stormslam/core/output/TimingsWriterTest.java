package org.stormslam.core.output;

import static org.junit.jupiter.api.Assertions.assertEquals;

import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.List;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.io.TempDir;
import org.stormslam.core.filter.StepReport;

class TimingsWriterTest {

  @TempDir Path dir;

  @Test
  void writesHeaderThenOneRowPerReport() throws IOException {
    Path file = dir.resolve("timings.csv");
    try (TimingsWriter w = TimingsWriter.open(file)) {
      w.append(new StepReport(0, 70.2899, 12.3456, 4200, 10.5, 1.25, 0.0004, false, 30));
      w.append(new StepReport(7, 71.5, 9, 0, 8, 1, 0.5, true, 14.25));
    }
    assertEquals(List.of(
        "reading,stamp,total_ms,score_evaluations,scan_match_ms,map_update_ms,resample_ms,"
            + "resampled,neff",
        "0,70.289900,12.346,4200,10.500,1.250,0.000,false,30.000",
        "7,71.500000,9.000,0,8.000,1.000,0.500,true,14.250"), Files.readAllLines(file));
  }

  @Test
  void emptyRunLeavesTheHeader() throws IOException {
    Path file = dir.resolve("timings.csv");
    TimingsWriter.open(file).close();
    assertEquals(List.of(TimingsWriter.HEADER), Files.readAllLines(file));
  }
}
