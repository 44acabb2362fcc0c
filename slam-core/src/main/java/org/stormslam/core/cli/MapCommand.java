package org.stormslam.core.cli;

import java.io.IOException;
import java.io.PrintWriter;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.List;
import java.util.Locale;
import java.util.Optional;
import java.util.concurrent.Callable;
import me.tongfei.progressbar.ProgressBar;
import me.tongfei.progressbar.ProgressBarBuilder;
import me.tongfei.progressbar.ProgressBarStyle;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.SlamProcessor;
import org.stormslam.core.filter.SlamProcessor.StepResult;
import org.stormslam.core.io.LogReaders;
import org.stormslam.core.sensor.LaserReading;
import picocli.CommandLine.Command;
import picocli.CommandLine.Mixin;
import picocli.CommandLine.Model.CommandSpec;
import org.stormslam.core.io.TrajectoryOverlay;
import picocli.CommandLine.Option;
import picocli.CommandLine.Parameters;
import picocli.CommandLine.Spec;

/** {@code stormslam map INPUT --serial}: maps a log with the serial core and writes the outputs. */
@Command(
    name = "map",
    mixinStandardHelpOptions = true,
    description = "Map a CARMEN log or Simbad CSV with the serial core.")
final class MapCommand implements Callable<Integer> {

  @Spec CommandSpec spec;

  @Parameters(index = "0", paramLabel = "INPUT", description = "CARMEN log or Simbad CSV")
  Path input;

  @Option(names = "--serial", description = "run the serial core (the only mode of this build)")
  boolean serial;

  @Mixin ConfigOptions configOptions;

  @Option(names = "--out", paramLabel = "DIR", defaultValue = "out",
      description = "output folder (default: ${DEFAULT-VALUE})")
  Path out;

  @Option(names = "--draw-trajectory", description = "draw the trajectory over map.png")
  boolean drawTrajectory;

  @Option(names = "--no-progress", description = "no progress bar")
  boolean noProgress;

  @Override
  public Integer call() throws IOException {
    if (!serial) {
      spec.commandLine().getErr().println(
          "stormslam: this build has the serial core only; add --serial");
      return 2;
    }
    SlamConfig cfg = configOptions.effective();
    List<LaserReading> readings = LogReaders.read(input);
    if (readings.isEmpty()) {
      throw new IOException(input + ": no laser readings in the file");
    }
    Files.createDirectories(out);
    SlamProcessor processor = new SlamProcessor(cfg);
    RunOutputs outputs = new RunOutputs(out, readings);
    long t0 = System.nanoTime();
    try (ProgressBar bar = progressBar(readings.size())) {
      for (LaserReading reading : readings) {
        Optional<StepResult> step = processor.process(reading);
        if (step.isPresent()) {
          outputs.timing(step.get().report());
          if (bar != null) {
            bar.setExtraMessage(String.format(Locale.ROOT, "%.0f ms/step",
                step.get().report().totalMs()));
          }
        }
        if (bar != null) {
          bar.step();
        }
      }
    }
    double seconds = (System.nanoTime() - t0) / 1e9;
    PrintWriter o = spec.commandLine().getOut();
    outputs.finish(processor.trajectory(), processor.map(), cfg)
        .ifPresent(why -> o.println("trajectory.clf not written: " + why));
    if (drawTrajectory) {
      TrajectoryOverlay.draw(out);
    }
    o.printf(Locale.ROOT, "%d readings, %d processed, %d particles, %.1f s; outputs in %s%n",
        readings.size(), processor.steps(), cfg.particles(), seconds, out);
    return 0;
  }

  private ProgressBar progressBar(int total) {
    if (noProgress) {
      return null;
    }
    return new ProgressBarBuilder()
        .setTaskName("mapping")
        .setInitialMax(total)
        .setStyle(ProgressBarStyle.ASCII)
        .setUnit(" readings", 1)
        .continuousUpdate()
        .build();
  }
}
