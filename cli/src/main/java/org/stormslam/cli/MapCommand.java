package org.stormslam.cli;

import java.io.IOException;
import java.io.PrintWriter;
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
import org.stormslam.core.sensor.LaserReading;
import picocli.CommandLine.Command;
import picocli.CommandLine.Mixin;
import picocli.CommandLine.Model.CommandSpec;
import picocli.CommandLine.Option;
import picocli.CommandLine.Spec;

/** {@code stormslam map INPUT --serial}: maps a log with the serial core and writes the outputs. */
@Command(
    name = "map",
    mixinStandardHelpOptions = true,
    description = "Map a bag, CARMEN log, Simbad CSV or wire scan file with the serial core.")
final class MapCommand implements Callable<Integer> {

  private static final int MAX_THREADS = 1024;

  @Spec CommandSpec spec;

  @Mixin RunFiles files;

  @Option(names = "--serial", description = "run the serial core (the only mode of this build)")
  boolean serial;

  @Mixin ConfigOptions configOptions;

  @Mixin WarmUpOption warmUp;

  @Option(names = "--threads", paramLabel = "T",
      description = "threads for the particle updates (default: all available cores, here "
          + "${DEFAULT-VALUE}); the output is the same for any T")
  int threads = Runtime.getRuntime().availableProcessors();

  @Override
  public Integer call() throws IOException, InterruptedException {
    if (!serial) {
      spec.commandLine().getErr().println(
          "stormslam: this build has the serial core only; add --serial");
      return 2;
    }
    if (threads < 1 || threads > MAX_THREADS) {
      throw new UsageException("--threads " + threads + ": expected 1 … " + MAX_THREADS);
    }
    Path input = files.input();
    Path out = files.out();
    SlamConfig cfg = configOptions.effective();
    OutputDir.prepare(out);
    List<LaserReading> readings =
        InputFile.open(input, out, null, spec.commandLine().getErr()).readings();
    RunOutputs outputs = new RunOutputs(out, readings);
    if (warmUp.asked()) {
      spec.commandLine().getErr().println("stormslam: warming up: the input mapped once");
      try (SlamProcessor warm = new SlamProcessor(cfg, threads)) {
        readings.forEach(warm::process);
      }
    }
    long t0 = System.nanoTime();
    try (SlamProcessor processor = new SlamProcessor(cfg, threads);
        ProgressBar bar = progressBar(readings.size())) {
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
      double seconds = (System.nanoTime() - t0) / 1e9;
      PrintWriter o = spec.commandLine().getOut();
      outputs.finish(processor.trajectory(), processor.map(), cfg)
          .ifPresent(why -> o.println("trajectory.clf not written: " + why));
      files.drawTrajectoryIfAsked();
      o.printf(Locale.ROOT, "%d readings, %d processed, %d particles, %.1f s; outputs in %s%n",
          readings.size(), processor.steps(), cfg.particles(), seconds, out);
    }
    return 0;
  }

  private ProgressBar progressBar(int total) {
    if (!files.progress()) {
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
