package org.stormslam.cli.local;

import java.io.IOException;
import java.io.PrintWriter;
import java.nio.file.Path;
import java.time.ZoneOffset;
import java.time.ZonedDateTime;
import java.time.format.DateTimeFormatter;
import java.util.ArrayList;
import java.util.List;
import java.util.Locale;
import java.util.Map;
import java.util.concurrent.Callable;
import java.util.concurrent.TimeUnit;
import org.stormslam.cli.CommandLines;
import org.stormslam.cli.ConfigOptions;
import org.stormslam.cli.InputFile;
import org.stormslam.cli.OutputDir;
import org.stormslam.cli.ReplayOptions;
import org.stormslam.cli.RunFiles;
import org.stormslam.cli.RunOutputs;
import org.stormslam.cli.TopologyOptions;
import org.stormslam.cli.UsageException;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.input.TrajectoryReader;
import org.stormslam.topology.checkpoint.Checkpoints;
import org.stormslam.topology.local.LocalStack;
import org.stormslam.topology.settings.TopologySettings;
import picocli.CommandLine.Command;
import picocli.CommandLine.Mixin;
import picocli.CommandLine.Option;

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

  @Mixin RunFiles files;

  @Mixin ConfigOptions configOptions;

  @Mixin TopologyOptions topologyOptions;

  @Mixin ReplayOptions replayOptions;

  @Option(names = "--view", paramLabel = "[HOST:]PORT",
      description = "serve the live page during the run (host default 127.0.0.1; docs/live-view.md)")
  String view;

  @Option(names = "--foxglove", paramLabel = "[HOST:]PORT", arity = "0..1",
      fallbackValue = "8765",
      description = "stream the run over the Foxglove WebSocket protocol (default 127.0.0.1:8765)")
  String foxglove;

  @Option(names = "--whole-maps",
      description = "the gateway acknowledges no maps: every map travels whole (wire version 1's way)")
  boolean wholeMaps;

  @Option(names = "--checkpoint-interval", paramLabel = "K",
      defaultValue = "" + Checkpoints.DEFAULT_INTERVAL,
      description = "checkpoint the filter after every K-th step, in memory: a task that stops"
          + " answering then costs a rewind, not the result; 0: no checkpoints (its particles"
          + " are dropped) (default: ${DEFAULT-VALUE})")
  int checkpointInterval;

  @Override
  public Integer call() throws Exception {
    PrintWriter err = new PrintWriter(System.err, true);
    Path input = files.input();
    Path out = files.out();
    // everything the user gave is checked before a server starts
    SlamConfig config = configOptions.effective();
    String session = sessionId(input);
    topologyOptions.settings(TopologySettings.BROKER_FROM_WORKER_ENVIRONMENT, null, session,
        config);
    String rate = replayOptions.rate();
    int window = replayOptions.window();
    if (checkpointInterval < 0) {
      throw new UsageException("--checkpoint-interval " + checkpointInterval + ": 0 or more");
    }
    OutputDir.prepare(out);
    // a bag: the gateway converts it once, so that the replay and trajectory.clf see the same
    // readings
    InputFile replayed = InputFile.open(input, out, session, err);
    String broker = replayOptions.broker();
    long t0 = System.nanoTime();
    err.println("stormslam: starting " + (broker == null ? "the embedded broker" : "the broker")
        + ", " + (topologyOptions.zk() == null ? "an embedded ZooKeeper"
            : "ZooKeeper " + topologyOptions.zk()) + " and a LocalCluster");
    int parallelism = topologyOptions.parallelism();
    try (LocalStack stack = LocalStack.start(broker, topologyOptions.zk())) {
      TopologySettings settings =
          topologyOptions.settings(stack.amqpUrl(), stack.zkConnect(), null, config);
      String topology = "stormslam-" + session;
      stack.submit(topology, settings, checkpointInterval == 0
          ? Map.of(Checkpoints.KEY_STORE, "none")
          : Map.of(Checkpoints.KEY_STORE, "memory", Checkpoints.KEY_INTERVAL, checkpointInterval));
      err.printf(Locale.ROOT, "stormslam: topology %s with %d ScanMatcher tasks, %d particles;"
          + " replaying %s (%s)%n", topology, parallelism, config.particles(), input, rate);
      List<String> replay = new ArrayList<>(List.of(InputFile.gatewayPython().toString(), "-m",
          "stormslam_gateway", "replay", replayed.file().toString(), "--zk", stack.zkConnect(),
          "--session", session, "--rate", rate, "--window", Integer.toString(window), "--out",
          out.toString(), "--timeout",
          Integer.toString(Math.max(30, 4 * topologyOptions.stepTimeoutSeconds()))));
      if (!files.progress()) {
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
    RunOutputs.writeCorrectedLog(replayed.readings(),
        TrajectoryReader.readTum(out.resolve("trajectory.tum")), out)
        .ifPresent(why -> err.println("trajectory.clf not written: " + why));
    RunOutputs.writeConfig(config, out);
    files.drawTrajectoryIfAsked();
    err.printf(Locale.ROOT, "stormslam: %d readings, %d particles, %d ScanMatcher tasks, %.1f s;"
        + " outputs in %s%n", replayed.readings().size(), config.particles(), parallelism,
        (System.nanoTime() - t0) / 1e9, out);
    return 0;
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
    System.exit(CommandLines.execute(new LocalMapCommand(), args));
  }
}
