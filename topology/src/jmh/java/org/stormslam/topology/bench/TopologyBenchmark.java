package org.stormslam.topology.bench;

import java.nio.file.Path;
import java.time.Duration;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.LinkedHashMap;
import java.util.List;
import java.util.Locale;
import java.util.Map;
import java.util.concurrent.ExecutorService;
import java.util.concurrent.Executors;
import java.util.concurrent.Future;
import org.apache.curator.framework.CuratorFramework;
import org.apache.curator.framework.CuratorFrameworkFactory;
import org.apache.curator.retry.RetryNTimes;
import org.stormslam.core.bench.CpuProbe;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.config.SlamConfigLoader;
import org.stormslam.core.filter.Particle;
import org.stormslam.core.filter.ParticleUpdater;
import org.stormslam.core.filter.SlamProcessor;
import org.stormslam.core.filter.UpdateGate;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.input.LogReaders;
import org.stormslam.core.map.PatchIds;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.wire.PoseReply.Timing;
import org.stormslam.core.wire.PoseReply;
import org.stormslam.topology.local.LocalStack;
import org.stormslam.topology.settings.TopologySettings;
import org.stormslam.topology.testing.WireGateway.Replies;
import org.stormslam.topology.testing.WireGateway;

/**
 * The paper's speed-up experiment in local mode: the serial core and then the topology at
 * p = 1 … 4 ScanMatcher tasks on the same readings, in one JVM, every reading processed (the
 * paper's Simbad setting by default), both after an unmeasured warm-up run. Prints, per run,
 * the median and mean time per processed reading, the speed-up over the serial core, the
 * median I/O overhead (total − max task compute − resampling compute), the median imbalance,
 * the map bytes moved per resampling, the median GC time and the score evaluations per particle
 * and reading (mean and standard deviation over the steps: the paper's "step count").
 *
 * <p>Arguments: {@code DATA_FILE CONFIG_YAML PARTICLES READINGS [KEY=VALUE...] P...}: the
 * KEY=VALUE pairs override the file's parameters (as {@code --set} does); see
 * tools/bench-topology.sh and tools/bench-paper.sh.
 */
public final class TopologyBenchmark {

  public static void main(String[] args) throws Exception {
    Path data = Path.of(args[0]);
    Map<String, Object> overrides = new LinkedHashMap<>();
    overrides.put(Parameter.particles.name(), Integer.parseInt(args[2]));
    List<Integer> pList = new ArrayList<>();
    for (String a : Arrays.copyOfRange(args, 4, args.length)) {
      int eq = a.indexOf('=');
      if (eq > 0) {
        overrides.put(a.substring(0, eq), Double.valueOf(a.substring(eq + 1)));
      } else {
        pList.add(Integer.parseInt(a));
      }
    }
    SlamConfig config = SlamConfigLoader.apply(SlamConfigLoader.load(Path.of(args[1])),
        overrides, "arguments");
    int count = Integer.parseInt(args[3]);
    int[] ps = pList.stream().mapToInt(Integer::intValue).toArray();
    List<LaserReading> all = LogReaders.read(data);
    List<LaserReading> readings = all.subList(0, Math.min(count, all.size()));
    System.out.printf(Locale.ROOT, "# %s: %d readings, %d particles, %d beams; %d cores%n",
        data.getFileName(), readings.size(), config.particles(),
        readings.get(0).laser().beamCount(), Runtime.getRuntime().availableProcessors());

    List<Double> serialMs = new ArrayList<>();
    List<Double> serialEvaluations = new ArrayList<>();
    // unmeasured passes warm the JIT up: at least one, and as many as ~10 000 particle updates
    // take (the default run's one pass), or a short run measures a half-compiled serial core
    int warmups = Math.max(1, 10_000 / (readings.size() * config.particles()));
    for (int pass = 0; pass <= warmups; pass++) {
      serialMs.clear();
      serialEvaluations.clear();
      SlamProcessor serial = new SlamProcessor(config);
      for (LaserReading r : readings) {
        serial.process(r).ifPresent(s -> {
          serialMs.add(s.report().totalMs());
          serialEvaluations.add((double) s.report().scoreEvaluations() / config.particles());
        });
      }
    }
    double serialMedian = median(serialMs);
    // columns after bytes_per_resampling were added later: readers of the older ones keep working
    System.out.println("run,steps,median_ms,mean_ms,speedup_median,compute_max_median_ms,"
        + "compute_mean_median_ms,io_median_ms,imbalance_median_ms,transfer_median_ms,"
        + "resamplings,bytes_per_resampling,gc_median_ms,evaluations_mean,evaluations_sd");
    System.out.printf(Locale.ROOT, "serial,%d,%.1f,%.1f,1.00,%.1f,%.1f,0,0,0,,,,%.1f,%.1f%n",
        serialMs.size(), serialMedian, mean(serialMs), serialMedian, serialMedian,
        mean(serialEvaluations), sd(serialEvaluations));
    // the machine's own ceiling: the particle updates alone, split over plain threads
    double oneThread = updateOnly(config, readings, 1);
    for (int threads : new int[] {1, 2}) {
      double ms = threads == 1 ? oneThread : updateOnly(config, readings, threads);
      System.out.printf(Locale.ROOT, "updates-only-%d-threads,,%.1f,,%.2f,,,,,,,,,,%n", threads,
          ms, oneThread / ms);
    }
    double probe = CpuProbe.twoThreadSpeedUp();
    System.out.printf(Locale.ROOT, "cpu-probe-2-threads,,,,%.2f,,,,,,,,,,%n", probe);
    try (LocalStack stack = LocalStack.start(null, null);
        CuratorFramework zk = CuratorFrameworkFactory.newClient(stack.zkConnect(),
            new RetryNTimes(3, 200))) {
      zk.start();
      // like the serial core's, the topology's code is warmed up by one unmeasured run first
      run(stack, zk, config, readings, ps[0], "bench-warmup");
      for (int p : ps) {
        Replies replies = run(stack, zk, config, readings, p, "bench-p" + p);
        List<Double> total = new ArrayList<>();
        List<Double> io = new ArrayList<>();
        List<Double> imbalance = new ArrayList<>();
        List<Double> computeMax = new ArrayList<>();
        List<Double> computeMean = new ArrayList<>();
        List<Double> transfer = new ArrayList<>();
        List<Double> gc = new ArrayList<>();
        List<Double> evaluations = new ArrayList<>();
        double bytes = 0;
        int resamplings = 0;
        for (PoseReply r : replies.poses().values()) {
          if (r.timings().isEmpty()) {
            continue; // a gated reading
          }
          total.add(timing(r, "total_ms"));
          io.add(timing(r, "io_ms"));
          imbalance.add(timing(r, "imbalance_ms"));
          computeMax.add(timing(r, "compute_max_ms"));
          computeMean.add(timing(r, "compute_mean_ms"));
          transfer.add(timing(r, "transfer_ms"));
          gc.add(timing(r, "gc_ms"));
          evaluations.add(timing(r, "score_evaluations") / config.particles());
          if (timing(r, "resampled") == 1) {
            resamplings++;
            bytes += timing(r, "bytes_moved");
          }
        }
        double m = median(total);
        System.out.printf(Locale.ROOT,
            "p=%d,%d,%.1f,%.1f,%.2f,%.1f,%.1f,%.2f,%.2f,%.2f,%d,%.0f,%.1f,%.1f,%.1f%n",
            p, total.size(), m, mean(total), serialMedian / m, median(computeMax),
            median(computeMean), median(io), median(imbalance), median(transfer), resamplings,
            resamplings == 0 ? 0 : bytes / resamplings, median(gc), mean(evaluations),
            sd(evaluations));
      }
    }
    System.exit(0);
  }

  /** One lossless replay of the readings through a fresh topology with p ScanMatcher tasks. */
  private static Replies run(LocalStack stack, CuratorFramework zk, SlamConfig config,
      List<LaserReading> readings, int p, String name) throws Exception {
    stack.submit(name, new TopologySettings(stack.amqpUrl(), stack.zkConnect(), null, p,
        config, Duration.ofSeconds(120)), Map.of());
    Replies replies = WireGateway.replay(stack.amqpUrl(), zk, name + "-" + System.nanoTime(),
        readings, 2, Duration.ofSeconds(600));
    stack.kill(name);
    return replies;
  }

  /**
   * Median ms per processed reading of {@link ParticleUpdater#update} over all particles split
   * into {@code threads} equal partitions run at once (no resampling, no Storm): how much two
   * cores of this machine give on this work by themselves.
   */
  private static double updateOnly(SlamConfig config, List<LaserReading> readings, int threads)
      throws Exception {
    int n = config.particles();
    int[][] indices = new int[threads][];
    Particle[][] particles = new Particle[threads][];
    ParticleUpdater[] updaters = new ParticleUpdater[threads];
    for (int t = 0; t < threads; t++) {
      indices[t] = java.util.stream.IntStream.range(t * n / threads, (t + 1) * n / threads)
          .toArray();
      particles[t] = new Particle[indices[t].length];
      updaters[t] = new ParticleUpdater(config, new PatchIds(t + 1));
    }
    UpdateGate gate = new UpdateGate(config);
    ExecutorService pool = Executors.newFixedThreadPool(threads);
    List<Double> ms = new ArrayList<>();
    Pose2D previous = null;
    long step = 0;
    for (int r = 0; r < readings.size(); r++) {
      LaserReading reading = readings.get(r);
      if (!gate.accept(reading)) {
        continue;
      }
      for (int t = 0; t < threads && step == 0; t++) {
        Arrays.setAll(particles[t], k -> ParticleUpdater.initialParticle(config,
            reading.odometry()));
      }
      long s = step;
      int index = r;
      Pose2D from = previous;
      Pose2D noise = gate.motionNoise();
      long t0 = System.nanoTime();
      List<Future<?>> work = new ArrayList<>();
      for (int t = 0; t < threads; t++) {
        int task = t;
        work.add(pool.submit(() -> updaters[task].update(s, index, reading, from, noise,
            indices[task], particles[task])));
      }
      for (Future<?> f : work) {
        f.get();
      }
      ms.add((System.nanoTime() - t0) / 1e6);
      previous = reading.odometry();
      step++;
    }
    pool.shutdown();
    return median(ms);
  }

  private static double timing(PoseReply r, String name) {
    for (Timing t : r.timings()) {
      if (t.name().equals(name)) {
        return t.millis();
      }
    }
    return Double.NaN;
  }

  private static double median(List<Double> xs) {
    double[] a = xs.stream().mapToDouble(Double::doubleValue).sorted().toArray();
    return a.length == 0 ? Double.NaN : a[a.length / 2];
  }

  private static double mean(List<Double> xs) {
    return xs.stream().mapToDouble(Double::doubleValue).average().orElse(Double.NaN);
  }

  private static double sd(List<Double> xs) {
    double m = mean(xs);
    return Math.sqrt(xs.stream().mapToDouble(x -> (x - m) * (x - m)).sum()
        / Math.max(1, xs.size() - 1));
  }
}
