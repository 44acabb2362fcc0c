package org.stormslam.topology.cluster;

import java.io.PrintWriter;
import java.nio.file.Path;
import java.util.List;
import java.util.Locale;
import java.util.concurrent.Callable;
import org.stormslam.core.cli.ConfigOptions;
import org.stormslam.core.config.ConfigException;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.topology.TopologySettings;
import org.stormslam.topology.gateway.GatewayReplay;
import org.stormslam.topology.gateway.MapRunOptions;
import picocli.CommandLine;
import picocli.CommandLine.Command;
import picocli.CommandLine.Mixin;
import picocli.CommandLine.Option;
import picocli.CommandLine.Parameters;

/**
 * {@code stormslam map INPUT --cluster}: maps through a running Storm cluster in one command.
 * Submits the topology (the shaded jar of {@code -Dstorm.jar}) for this one session, waits
 * until every executor runs, replays the input through the gateway into the broker of
 * {@value SubmitTopology#BROKER_URL_ENV} (which the supervisors were started with too), writes
 * the outputs of local mode ({@link GatewayReplay}) and kills the topology, also when the
 * replay fails. Run by {@code tools/cluster.sh map}, with the cluster's storm.yaml on the
 * classpath and its ZooKeeper as {@code --zk}. Exit codes: 0 mapped, 1 the cluster refused or
 * the replay failed, 2 bad arguments or environment.
 */
@Command(
    name = "map",
    mixinStandardHelpOptions = true,
    description = "Map a bag, CARMEN log or Simbad CSV through a running Storm cluster.")
public final class ClusterMapCommand implements Callable<Integer> {

  /** Submit → every executor running takes ~15–20 s on 2 cores (docs/cluster.md). */
  private static final int ACTIVE_TIMEOUT_SECONDS = 120;

  @Parameters(index = "0", paramLabel = "INPUT",
      description = "ROS1/ROS2 bag, CARMEN log, Simbad CSV or wire scan file")
  Path input;

  @Mixin ConfigOptions configOptions;

  @Mixin MapRunOptions run;

  @Option(names = "--cluster", description = "(the launcher's switch to this command)")
  boolean cluster;

  @Option(names = "--workers", paramLabel = "W", defaultValue = "2",
      description = "worker processes (default: ${DEFAULT-VALUE}; the scheduler spreads them"
          + " over the supervisors)")
  int workers;

  @Option(names = "--zk", paramLabel = "CONNECT", required = true,
      description = "the cluster's ZooKeeper, where the gateway registers (tools/cluster.sh"
          + " passes it)")
  String zk;

  public static void main(String[] args) {
    System.exit(new CommandLine(new ClusterMapCommand()).execute(args));
  }

  @Override
  public Integer call() throws Exception {
    PrintWriter err = new PrintWriter(System.err, true);
    String problem = SubmitTopology.environmentProblem();
    if (problem != null) {
      return fail(err, 2, problem);
    }
    if (workers < 1) {
      return fail(err, 2, "--workers must be ≥ 1: " + workers);
    }
    Path root = Path.of(System.getProperty("stormslam.root", ".")).toAbsolutePath();
    GatewayReplay gateway = new GatewayReplay(root, input, run, err);
    SlamConfig config;
    TopologySettings settings;
    try {
      config = configOptions.effective();
      // the workers read the broker URL from their own environment (see SubmitTopology)
      settings = new TopologySettings(TopologySettings.BROKER_FROM_WORKER_ENVIRONMENT, zk,
          gateway.session(), run.parallelism, config, run.stepTimeout());
    } catch (ConfigException | IllegalArgumentException e) {
      return fail(err, 2, e.getMessage());
    }
    List<LaserReading> readings = gateway.prepare();
    long t0 = System.nanoTime();
    String name = "stormslam-" + gateway.session();
    if (SubmitTopology.submit(name, settings, workers) != 0) {
      return 1;
    }
    int code;
    try {
      if (ClusterControl.run("wait-active", name, "--timeout",
          Integer.toString(ACTIVE_TIMEOUT_SECONDS)) != 0) {
        return fail(err, 1, name + " did not start on the cluster (see the supervisors' logs)");
      }
      err.printf(Locale.ROOT, "stormslam: topology %s with %d ScanMatcher tasks on %d workers,"
          + " %d particles; replaying %s (%s)%n", name, run.parallelism, workers,
          config.particles(), input, run.rate);
      code = gateway.replay(System.getenv(SubmitTopology.BROKER_URL_ENV), zk, run);
    } finally {
      ClusterControl.run("kill", name, "--wait", "0", "--timeout", "30");
    }
    if (code != 0) {
      return fail(err, 1, "the gateway replay failed (exit " + code + ")");
    }
    gateway.finish(readings, config);
    err.printf(Locale.ROOT, "stormslam: %d readings, %d particles, %d ScanMatcher tasks on the"
        + " cluster, %.1f s; outputs in %s%n", readings.size(), config.particles(),
        run.parallelism, (System.nanoTime() - t0) / 1e9, run.out);
    return 0;
  }

  private static int fail(PrintWriter err, int code, String message) {
    err.println("stormslam: " + message);
    return code;
  }
}
