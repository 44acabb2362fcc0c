package org.stormslam.core.bench;

import java.nio.file.Path;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.List;
import java.util.Locale;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.config.SlamConfigLoader;
import org.stormslam.core.filter.SlamProcessor;
import org.stormslam.core.input.LogReaders;
import org.stormslam.core.sensor.LaserReading;

/**
 * {@code --threads 2} against {@code --threads 1}, paired: rounds of one pass over the same
 * readings with each thread count in turn, then the CPU probe ({@link CpuProbe}), so that every
 * round's speed-up sits beside what the machine gave two threads in that moment. After one
 * unmeasured warm-up pass per thread count. Prints a CSV row per round and the medians.
 *
 * <p>Arguments: {@code DATA_FILE CONFIG_YAML|ros PARTICLES READINGS ROUNDS}; see
 * tools/bench-threads.sh.
 */
public final class ThreadsBenchmark {

  private static final int[] THREADS = {1, 2};

  public static void main(String[] args) throws Exception {
    Path data = Path.of(args[0]);
    SlamConfig base = args[1].equals("ros")
        ? SlamConfig.defaults() : SlamConfigLoader.load(Path.of(args[1]));
    SlamConfig config = base.with(Parameter.particles, Integer.parseInt(args[2]));
    List<LaserReading> all = LogReaders.read(data);
    List<LaserReading> readings = all.subList(0, Math.min(Integer.parseInt(args[3]), all.size()));
    int rounds = Integer.parseInt(args[4]);
    System.out.printf(Locale.ROOT, "# %s: %d readings, %d particles, %d beams; %d cores%n",
        data.getFileName(), readings.size(), config.particles(),
        readings.get(0).laser().beamCount(), Runtime.getRuntime().availableProcessors());
    for (int t : THREADS) {
      pass(config, readings, t); // warm-up
    }
    System.out.println("round,t1_median_ms,t2_median_ms,speedup,cpu_probe,speedup_over_probe");
    List<Double> speedUps = new ArrayList<>();
    List<Double> probes = new ArrayList<>();
    List<Double> ratios = new ArrayList<>();
    double[][] ms = new double[THREADS.length][rounds];
    for (int r = 0; r < rounds; r++) {
      for (int k = 0; k < THREADS.length; k++) {
        // alternate the order so neither count always runs first in a round
        int t = (r % 2 == 0) ? k : THREADS.length - 1 - k;
        ms[t][r] = pass(config, readings, THREADS[t]);
      }
      double probe = CpuProbe.twoThreadSpeedUp();
      double speedUp = ms[0][r] / ms[1][r];
      speedUps.add(speedUp);
      probes.add(probe);
      ratios.add(speedUp / probe);
      System.out.printf(Locale.ROOT, "%d,%.1f,%.1f,%.2f,%.2f,%.2f%n",
          r, ms[0][r], ms[1][r], speedUp, probe, speedUp / probe);
    }
    System.out.printf(Locale.ROOT, "median,%.1f,%.1f,%.2f,%.2f,%.2f%n",
        Median.of(Arrays.stream(ms[0]).boxed().toList()),
        Median.of(Arrays.stream(ms[1]).boxed().toList()),
        Median.of(speedUps), Median.of(probes), Median.of(ratios));
  }

  /** Median ms per processed reading of one pass on {@code threads} threads. */
  private static double pass(SlamConfig config, List<LaserReading> readings, int threads) {
    List<Double> ms = new ArrayList<>();
    try (SlamProcessor p = new SlamProcessor(config, threads)) {
      for (LaserReading r : readings) {
        p.process(r).ifPresent(s -> ms.add(s.report().totalMs()));
      }
    }
    return Median.of(ms);
  }
}
