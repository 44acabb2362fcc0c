package org.stormslam.cli.cluster;

import java.io.PrintWriter;
import java.util.Locale;
import java.util.Map;
import java.util.concurrent.Callable;
import org.stormslam.cli.CommandLines;
import org.stormslam.cli.ConfigOptions;
import org.stormslam.cli.GatewayReplay;
import org.stormslam.cli.ReplayOptions;
import org.stormslam.cli.RunFiles;
import org.stormslam.cli.TopologyOptions;
import org.stormslam.cli.UsageException;
import org.stormslam.cli.WarmUpOption;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.topology.settings.TopologySettings;
import picocli.CommandLine.Command;
import picocli.CommandLine.Mixin;
import picocli.CommandLine.Option;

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

  @Mixin RunFiles files;

  @Mixin ConfigOptions configOptions;

  @Mixin TopologyOptions topologyOptions;

  @Mixin ReplayOptions replayOptions;

  @Mixin WarmUpOption warmUp;

  @Option(names = "--cluster", description = "(the launcher's switch to this command)")
  boolean cluster;

  @Option(names = "--workers", paramLabel = "W", defaultValue = "2",
      description = "worker processes (default: ${DEFAULT-VALUE}; the scheduler spreads them"
          + " over the supervisors)")
  int workers;

  public static void main(String[] args) {
    System.exit(CommandLines.execute(new ClusterMapCommand(), args));
  }

  @Override
  public Integer call() throws Exception {
    PrintWriter err = new PrintWriter(System.err, true);
    String problem = SubmitTopology.environmentProblem();
    if (problem != null) {
      throw new UsageException(problem);
    }
    if (workers < 1) {
      throw new UsageException("--workers must be ≥ 1: " + workers);
    }
    String zk = topologyOptions.zk();
    if (zk == null) {
      throw new UsageException("--zk: the cluster's ZooKeeper (tools/cluster.sh passes it)");
    }
    SlamConfig config = configOptions.effective();
    Map<String, Object> extra = topologyOptions.stormConf(true);
    GatewayReplay gateway = GatewayReplay.prepare(files, replayOptions, err);
    // the workers read the broker URL from their own environment (see SubmitTopology)
    TopologySettings settings = topologyOptions.settings(
        TopologySettings.BROKER_FROM_WORKER_ENVIRONMENT, zk, gateway.session(), config);
    long t0 = System.nanoTime();
    String name = "stormslam-" + gateway.session();
    if (SubmitTopology.submit(name, settings, workers, extra) != 0) {
      return 1;
    }
    int code;
    try {
      if (ClusterControl.run("wait-active", name, "--timeout",
          Integer.toString(ACTIVE_TIMEOUT_SECONDS)) != 0) {
        err.println("stormslam: " + name + " did not start on the cluster (see the supervisors'"
            + " logs)");
        return 1;
      }
      err.printf(Locale.ROOT, "stormslam: topology %s with %d ScanMatcher tasks on %d workers,"
          + " %d particles; replaying %s (%s)%n", name, settings.scanMatchers(), workers,
          config.particles(), files.input(), replayOptions.rate());
      String broker = System.getenv(SubmitTopology.BROKER_URL_ENV);
      int stepTimeout = topologyOptions.stepTimeoutSeconds();
      code = warmUp.asked() ? gateway.warmUp(broker, zk, stepTimeout) : 0;
      if (code == 0) {
        code = gateway.replay(broker, zk, stepTimeout);
      }
    } finally {
      ClusterControl.run("kill", name, "--wait", "0", "--timeout", "30");
      for (String session : gateway.sessions()) {
        topologyOptions.removeSession(session, System.getenv(SubmitTopology.BROKER_URL_ENV), true,
            err);
      }
    }
    if (code != 0) {
      err.println("stormslam: the gateway replay failed (exit " + code + ")");
      return 1;
    }
    gateway.finish(config);
    err.printf(Locale.ROOT, "stormslam: %d readings, %d particles, %d ScanMatcher tasks on the"
        + " cluster, %.1f s; outputs in %s%n", gateway.readings().size(), config.particles(),
        settings.scanMatchers(), (System.nanoTime() - t0) / 1e9, files.out());
    return 0;
  }
}
