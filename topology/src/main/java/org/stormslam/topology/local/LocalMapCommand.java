package org.stormslam.topology.local;

import java.io.IOException;
import java.io.PrintWriter;
import java.nio.file.Files;
import java.nio.file.Path;
import java.time.Duration;
import java.time.ZoneOffset;
import java.time.ZonedDateTime;
import java.time.format.DateTimeFormatter;
import java.util.ArrayList;
import java.util.List;
import java.util.Locale;
import java.util.Map;
import java.util.concurrent.Callable;
import java.util.concurrent.TimeUnit;
import org.stormslam.core.cli.ConfigOptions;
import org.stormslam.core.cli.RunOutputs;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.io.LogReaders;
import org.stormslam.core.io.TrajectoryOverlay;
import org.stormslam.core.io.TrajectoryReader;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.topology.TopologySettings;
import picocli.CommandLine;
import picocli.CommandLine.Command;
import picocli.CommandLine.Mixin;
import picocli.CommandLine.Option;
import picocli.CommandLine.Parameters;

/**
 * {@code stormslam map INPUT}: the local runner. Starts the embedded default (ZooKeeper,
 * AMQP broker, LocalCluster — or uses the servers given), submits the topology, replays the
 * input through the gateway, which writes the map, the trajectory and the timings, then adds
 * the corrected CARMEN log and the configuration, as the serial path does.
 */
@Command(
    name = "map",
    mixinStandardHelpOptions = true,
    description = "Map a bag, CARMEN log or Simbad CSV with the Storm topology (local mode).")
public final class LocalMapCommand implements Callable<Integer> {

  @Parameters(index = "0", paramLabel = "INPUT",
      description = "ROS1/ROS2 bag, CARMEN log, Simbad CSV or wire scan file")
  Path input;

  @Mixin ConfigOptions configOptions;

  @Option(names = "--parallelism", paramLabel = "P", defaultValue = "2",
      description = "ScanMatcher tasks (default: ${DEFAULT-VALUE})")
  int parallelism;

  @Option(names = "--rate", defaultValue = "lossless",
      description = "lossless | realtime | max (default: ${DEFAULT-VALUE})")
  String rate;

  @Option(names = "--window", paramLabel = "N", defaultValue = "8",
      description = "lossless: scans in flight at most (default: ${DEFAULT-VALUE}); gated scans"
          + " are answered at once, so a few in flight keep the topology busy")
  int window;

  @Option(names = "--broker", paramLabel = "URL",
      description = "a running AMQP broker (default: $STORMSLAM_BROKER_URL, else embedded)")
  String broker;

  @Option(names = "--zk", paramLabel = "CONNECT",
      description = "a running ZooKeeper (default: embedded)")
  String zk;

  @Option(names = "--out", paramLabel = "DIR", defaultValue = "out",
      description = "output folder (default: ${DEFAULT-VALUE})")
  Path out;

  @Option(names = "--step-timeout", paramLabel = "SECONDS", defaultValue = "10",
      description = "longest wait of any step phase (default: ${DEFAULT-VALUE})")
  int stepTimeoutSeconds;

  @Option(names = "--no-progress", description = "no progress bar")
  boolean noProgress;

  @Option(names = "--view", paramLabel = "[HOST:]PORT",
      description = "serve the live page during the run (host default 127.0.0.1; docs/live-view.md)")
  String view;

  @Option(names = "--foxglove", paramLabel = "[HOST:]PORT", arity = "0..1",
      fallbackValue = "8765",
      description = "stream the run over the Foxglove WebSocket protocol (default 127.0.0.1:8765)")
  String foxglove;

  @Option(names = "--draw-trajectory", description = "draw the trajectory over map.png")
  boolean drawTrajectory;

  @Option(names = "--whole-maps",
      description = "the gateway acknowledges no maps: every map travels whole (wire version 1's way)")
  boolean wholeMaps;

  @Override
  public Integer call() throws Exception {
    PrintWriter err = new PrintWriter(System.err, true);
    SlamConfig config = configOptions.effective();
    Path root = Path.of(System.getProperty("stormslam.root", ".")).toAbsolutePath();
    Path python = root.resolve(".venv/bin/python");
    Files.createDirectories(out);
    String session = sessionId(input);
    Path replayed = input;
    if (!readableHere(input)) {
      // a bag: the gateway converts it once, so that the replay and trajectory.clf see the
      // same readings
      replayed = out.resolve("input.bin");
      run(List.of(python.toString(), "-m", "stormslam_gateway", "convert", input.toString(),
          replayed.toString(), "--session", session), Map.of(), err);
    }
    List<LaserReading> readings = LogReaders.read(replayed);
    if (broker == null) {
      broker = System.getenv("STORMSLAM_BROKER_URL");
    }
    long t0 = System.nanoTime();
    err.println("stormslam: starting " + (broker == null ? "the embedded broker" : "the broker")
        + ", " + (zk == null ? "an embedded ZooKeeper" : "ZooKeeper " + zk)
        + " and a LocalCluster");
    try (LocalStack stack = LocalStack.start(broker, zk)) {
      TopologySettings settings = new TopologySettings(stack.amqpUrl(), stack.zkConnect(), null,
          parallelism, config, Duration.ofSeconds(stepTimeoutSeconds));
      String topology = "stormslam-" + session;
      stack.submit(topology, settings, Map.of());
      err.printf(Locale.ROOT, "stormslam: topology %s with %d ScanMatcher tasks, %d particles;"
          + " replaying %s (%s)%n", topology, parallelism, config.particles(), input, rate);
      List<String> replay = new ArrayList<>(List.of(python.toString(), "-m", "stormslam_gateway",
          "replay", replayed.toString(), "--zk", stack.zkConnect(), "--session", session,
          "--rate", rate, "--window", Integer.toString(window), "--out", out.toString(),
          "--timeout",
          Integer.toString(Math.max(30, 4 * stepTimeoutSeconds))));
      if (noProgress) {
        replay.add("--no-progress");
      }
      if (wholeMaps) {
        replay.add("--whole-maps");
      }
      if (view != null) {
        replay.addAll(List.of("--view", view));
      }
      if (foxglove != null) {
        replay.addAll(List.of("--foxglove", foxglove));
      }
      // the password travels in the environment, never on a command line
      int code = run(replay, Map.of("STORMSLAM_BROKER_URL", stack.amqpUrl()), err);
      stack.kill(topology);
      if (code != 0) {
        err.println("stormslam: the gateway replay failed (exit " + code + ")");
        return code;
      }
    }
    RunOutputs.writeCorrectedLog(readings, TrajectoryReader.readTum(out.resolve("trajectory.tum")),
        out).ifPresent(why -> err.println("trajectory.clf not written: " + why));
    RunOutputs.writeConfig(config, out);
    if (drawTrajectory && Files.exists(out.resolve("map.yaml"))) {
      TrajectoryOverlay.draw(out);
    }
    err.printf(Locale.ROOT, "stormslam: %d readings, %d particles, %d ScanMatcher tasks, %.1f s;"
        + " outputs in %s%n", readings.size(), config.particles(), parallelism,
        (System.nanoTime() - t0) / 1e9, out);
    return 0;
  }

  private static boolean readableHere(Path input) {
    String name = input.getFileName().toString().toLowerCase(Locale.ROOT);
    return !Files.isDirectory(input) && !name.endsWith(".bag") && !name.endsWith(".mcap")
        && !name.endsWith(".db3");
  }

  /** {@code <input stem>-<UTC time>-<pid>}, as the gateway names sessions. */
  static String sessionId(Path input) {
    String stem = input.getFileName().toString().replaceFirst("\\.[^.]*$", "")
        .replaceAll("[^A-Za-z0-9_-]", "_");
    String time = ZonedDateTime.now(ZoneOffset.UTC)
        .format(DateTimeFormatter.ofPattern("yyyyMMdd'T'HHmmss"));
    String id = stem + "-" + time + "-" + ProcessHandle.current().pid();
    return id.length() <= 64 ? id : id.substring(id.length() - 64);
  }

  private static int run(List<String> command, Map<String, String> env, PrintWriter err)
      throws IOException, InterruptedException {
    ProcessBuilder pb = new ProcessBuilder(command).inheritIO();
    pb.environment().putAll(env);
    Process p = pb.start();
    if (!p.waitFor(6, TimeUnit.HOURS)) {
      p.destroyForcibly();
      err.println("stormslam: " + command.get(3) + " did not finish");
      return 1;
    }
    return p.exitValue();
  }

  public static void main(String[] args) {
    System.exit(new CommandLine(new LocalMapCommand()).execute(args));
  }
}
