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
import org.stormslam.core.bench.Median;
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
import org.stormslam.topology.bench.CpuSplit.Share;
import org.stormslam.topology.local.LocalStack;
import org.stormslam.topology.settings.TopologySettings;
import org.stormslam.topology.testing.WireGateway.Replies;
import org.stormslam.topology.testing.WireGateway;

/**
 * The paper's speed-up experiment in local mode: the serial core and then the topology at
 * p = 1 … 4 ScanMatcher tasks on the same readings, in one JVM, every reading processed (the
 * paper's Simbad setting by default), both after unmeasured warm-up runs. Prints, per run,
 * the median and mean time per processed reading, the speed-up over the serial core, the
 * median I/O overhead (total − max task compute − resampling compute), the median imbalance,
 * the map bytes moved per resampling, the median GC time and the score evaluations per particle
 * and reading (mean and standard deviation over the steps: the paper's "step count"), and the
 * CPU per reading of the ScanMatcher tasks' threads and of all the rest of the JVM while they
 * compute ({@link CpuSplit}; for the serial row, its thread against the rest).
 *
 * <p>Arguments: {@code DATA_FILE CONFIG_YAML PARTICLES READINGS [rounds=R] [KEY=VALUE...] P...}:
 * the KEY=VALUE pairs override the file's parameters (as {@code --set} does); with R rounds
 * (default 1) the p runs are repeated R times, each round after a serial run of its own, and a
 * p's speed-up is the median of its rounds' (its other columns, and the serial row's, pool the
 * rounds' steps, but for the CPU per reading: the median round's, as a round on a slow minute of
 * this VM takes more CPU for the same work, and its mean would not go with a median time); see
 * tools/bench-topology.sh and tools/bench-paper.sh.
 */
public final class TopologyBenchmark {

  /** The argument {@code rounds=R}: R rounds of the serial core and each p, interleaved. */
  private static final String ROUNDS = "rounds=";

  public static void main(String[] args) throws Exception {
    Path data = Path.of(args[0]);
    Map<String, Object> overrides = new LinkedHashMap<>();
    overrides.put(Parameter.particles.name(), Integer.parseInt(args[2]));
    List<Integer> pList = new ArrayList<>();
    int rounds = 1;
    for (String a : Arrays.copyOfRange(args, 4, args.length)) {
      int eq = a.indexOf('=');
      if (a.startsWith(ROUNDS)) {
        rounds = Integer.parseInt(a.substring(ROUNDS.length()));
      } else if (eq > 0) {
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

    // unmeasured passes warm the JIT up: at least one, and as many as ~10 000 particle updates
    // take (the default run's one pass), or a short run measures a half-compiled serial core
    int warmups = Math.max(1, 10_000 / (readings.size() * config.particles()));
    for (int pass = 0; pass < warmups; pass++) {
      serialPass(config, readings, new ArrayList<>(), new ArrayList<>());
    }
    // the serial core's steps, pooled over the rounds, and its CPU per round (each round runs it
    // once)
    List<Double> serialMs = new ArrayList<>();
    List<Double> serialEvaluations = new ArrayList<>();
    List<Share> serialCpu = new ArrayList<>(List.of(serialRound(config, readings, serialMs,
        serialEvaluations)));
    // columns after bytes_per_resampling were added later: readers of the older ones keep working
    System.out.println("run,steps,median_ms,mean_ms,speedup_median,compute_max_median_ms,"
        + "compute_mean_median_ms,io_median_ms,imbalance_median_ms,transfer_median_ms,"
        + "resamplings,bytes_per_resampling,gc_median_ms,evaluations_mean,evaluations_sd,"
        + "task_cpu_ms,other_cpu_ms,jit_ms");
    // the machine's own ceiling: the particle updates alone, split over plain threads
    double oneThread = updateOnly(config, readings, 1);
    for (int threads : new int[] {1, 2}) {
      double ms = threads == 1 ? oneThread : updateOnly(config, readings, threads);
      System.out.printf(Locale.ROOT, "updates-only-%d-threads,,%.1f,,%.2f,,,,,,,,,,,,,%n",
          threads, ms, oneThread / ms);
    }
    // the ceiling again in each round beside its serial run: its row is their median
    List<Double> probes = new ArrayList<>(List.of(CpuProbe.twoThreadSpeedUp()));
    try (LocalStack stack = LocalStack.start(null, null);
        CuratorFramework zk = CuratorFrameworkFactory.newClient(stack.zkConnect(),
            new RetryNTimes(3, 200))) {
      zk.start();
      // like the serial core's, the topology's code is warmed up by unmeasured runs first: at the
      // fewest tasks and at the most, since the code a step runs once per task and reading (a
      // tuple's handling, the maps moved between tasks, which p = 1 never does) is far from
      // compiled after one run of 100 readings at p = 1 (that warm-up left round 1 of every p
      // taking 20–50 ms of JIT and up to a third more task CPU per reading than rounds 2 and 3),
      // and runs most often with the most tasks (one at every p, as tried, made round 1 like the
      // others but took --quick to 595 s of its 600). More do not make the JIT quiet: each
      // topology's start and end, and Storm's, the broker's and ZooKeeper's periodic work, keep
      // it compiling for 5–12% of a run's time over five warm-up runs (-XX:+PrintCompilation:
      // Storm, Qpid and ZooKeeper code; the particle updates' methods stay compiled); the jit_ms
      // column shows what it takes
      int fewest = Arrays.stream(ps).min().orElseThrow();
      int most = Arrays.stream(ps).max().orElseThrow();
      run(stack, zk, config, readings, fewest, "bench-warmup-p" + fewest);
      if (most != fewest) {
        run(stack, zk, config, readings, most, "bench-warmup-p" + most);
      }
      Map<Integer, List<PoseReply>> replies = new LinkedHashMap<>();
      Map<Integer, List<Double>> speedUps = new LinkedHashMap<>();
      Map<Integer, List<Share>> cpu = new LinkedHashMap<>();
      for (int round = 0; round < rounds; round++) {
        // each further round first runs the serial core again: its p's speed-ups are over that
        // run (this VM's speed drifts over minutes), and a p's figure is their median
        double serialOfRound;
        if (round == 0) {
          serialOfRound = Median.of(serialMs);
        } else {
          List<Double> again = new ArrayList<>();
          serialCpu.add(serialRound(config, readings, again, new ArrayList<>()));
          serialOfRound = Median.of(again);
          serialMs.addAll(again);
          probes.add(CpuProbe.twoThreadSpeedUp());
        }
        double probe = probes.get(round);
        for (int p : ps) {
          CpuSplit split = CpuSplit.start();
          List<PoseReply> ofRound = processed(run(stack, zk, config, readings, p,
              "bench-p" + p + "-r" + round));
          Share share = split.share(ofRound.size());
          cpu.computeIfAbsent(p, k -> new ArrayList<>()).add(share);
          replies.computeIfAbsent(p, k -> new ArrayList<>()).addAll(ofRound);
          double m = Median.of(timings(ofRound, "total_ms"));
          speedUps.computeIfAbsent(p, k -> new ArrayList<>()).add(serialOfRound / m);
          System.out.printf(Locale.ROOT, "# round %d: serial %.1f ms, p=%d %.1f ms (%.2f, %.2f of"
              + " the round's probe %.2f); CPU per reading: tasks %.1f ms, the rest %.1f ms"
              + " (the JIT %.1f)%n", round + 1, serialOfRound, p, m, serialOfRound / m,
              serialOfRound / m / probe, probe, share.taskPerStep(), share.otherPerStep(),
              share.jitPerStep());
        }
      }
      double serialMedian = Median.of(serialMs);
      Share serialShare = Share.medianOf(serialCpu);
      System.out.printf(Locale.ROOT,
          "serial,%d,%.1f,%.1f,1.00,%.1f,%.1f,0,0,0,,,,%.1f,%.1f,%.1f,%.1f,%.1f%n",
          serialMs.size() / rounds, serialMedian, mean(serialMs), serialMedian, serialMedian,
          mean(serialEvaluations), sd(serialEvaluations), serialShare.taskPerStep(),
          serialShare.otherPerStep(), serialShare.jitPerStep());
      System.out.printf(Locale.ROOT, "cpu-probe-2-threads,,,,%.2f,,,,,,,,,,,,,%n",
          Median.of(probes));
      for (int p : ps) {
        List<PoseReply> steps = replies.get(p);
        double bytes = 0;
        int resamplings = 0;
        for (PoseReply r : steps) {
          if (timing(r, "resampled") == 1) {
            resamplings++;
            bytes += timing(r, "bytes_moved");
          }
        }
        List<Double> total = timings(steps, "total_ms");
        List<Double> evaluations = timings(steps, "score_evaluations");
        Share share = Share.medianOf(cpu.get(p));
        evaluations.replaceAll(e -> e / config.particles());
        System.out.printf(Locale.ROOT,
            "p=%d,%d,%.1f,%.1f,%.2f,%.1f,%.1f,%.2f,%.2f,%.2f,%d,%.0f,%.1f,%.1f,%.1f"
                + ",%.1f,%.1f,%.1f%n",
            p, total.size() / rounds, Median.of(total), mean(total), Median.of(speedUps.get(p)),
            Median.of(timings(steps, "compute_max_ms")),
            Median.of(timings(steps, "compute_mean_ms")),
            Median.of(timings(steps, "io_ms")), Median.of(timings(steps, "imbalance_ms")),
            Median.of(timings(steps, "transfer_ms")), resamplings / rounds,
            resamplings == 0 ? 0 : bytes / resamplings, Median.of(timings(steps, "gc_ms")),
            mean(evaluations), sd(evaluations), share.taskPerStep(), share.otherPerStep(),
            share.jitPerStep());
      }
    }
    System.exit(0);
  }

  /** The replies of the processed readings (the gated ones carry no timings). */
  private static List<PoseReply> processed(Replies replies) {
    List<PoseReply> steps = new ArrayList<>(replies.poses().values());
    steps.removeIf(r -> r.timings().isEmpty());
    return steps;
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
    return Median.of(ms);
  }

  /** One measured pass of the serial core, with its thread's CPU and the rest's meanwhile. */
  private static Share serialRound(SlamConfig config, List<LaserReading> readings,
      List<Double> ms, List<Double> evaluations) {
    return CpuSplit.onThisThread(() -> {
      serialPass(config, readings, ms, evaluations);
      return ms.size();
    });
  }

  /** One pass of the serial core: its ms and score evaluations per particle, by processed reading. */
  private static void serialPass(SlamConfig config, List<LaserReading> readings, List<Double> ms,
      List<Double> evaluations) {
    SlamProcessor serial = new SlamProcessor(config);
    for (LaserReading r : readings) {
      serial.process(r).ifPresent(s -> {
        ms.add(s.report().totalMs());
        evaluations.add((double) s.report().scoreEvaluations() / config.particles());
      });
    }
  }

  private static List<Double> timings(List<PoseReply> replies, String name) {
    List<Double> values = new ArrayList<>(replies.size());
    for (PoseReply r : replies) {
      values.add(timing(r, name));
    }
    return values;
  }

  private static double timing(PoseReply r, String name) {
    for (Timing t : r.timings()) {
      if (t.name().equals(name)) {
        return t.millis();
      }
    }
    return Double.NaN;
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
