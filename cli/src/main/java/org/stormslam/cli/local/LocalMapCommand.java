package org.stormslam.cli.local;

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
import org.stormslam.cli.WarmUpOption;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.topology.local.LocalStack;
import org.stormslam.topology.settings.TopologySettings;
import picocli.CommandLine.Command;
import picocli.CommandLine.Mixin;

/**
 * {@code stormslam map INPUT}: the local runner. Starts the embedded default (ZooKeeper,
 * AMQP broker, LocalCluster — or uses the servers given), submits the topology and replays the
 * input through the gateway ({@link GatewayReplay}).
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

  @Mixin WarmUpOption warmUp;

  @Override
  public Integer call() throws Exception {
    PrintWriter err = new PrintWriter(System.err, true);
    // everything the user gave is checked before a server starts
    SlamConfig config = configOptions.effective();
    // (the settings' checks: parallelism against particles, the timeout; any valid session)
    topologyOptions.settings(TopologySettings.BROKER_FROM_WORKER_ENVIRONMENT, null, "check",
        config);
    Map<String, Object> conf = topologyOptions.stormConf(false);
    GatewayReplay gateway = GatewayReplay.prepare(files, replayOptions, err);
    String broker = replayOptions.broker();
    long t0 = System.nanoTime();
    err.println("stormslam: starting " + (broker == null ? "the embedded broker" : "the broker")
        + ", " + (topologyOptions.zk() == null ? "an embedded ZooKeeper"
            : "ZooKeeper " + topologyOptions.zk()) + " and a LocalCluster");
    int parallelism = topologyOptions.parallelism();
    try (LocalStack stack = LocalStack.start(broker, topologyOptions.zk())) {
      TopologySettings settings =
          topologyOptions.settings(stack.amqpUrl(), stack.zkConnect(), null, config);
      String topology = "stormslam-" + gateway.session();
      stack.submit(topology, settings, conf);
      err.printf(Locale.ROOT, "stormslam: topology %s with %d ScanMatcher tasks, %d particles;"
          + " replaying %s (%s)%n", topology, parallelism, config.particles(), files.input(),
          replayOptions.rate());
      int stepTimeout = topologyOptions.stepTimeoutSeconds();
      int code = warmUp.asked() ? gateway.warmUp(stack.amqpUrl(), stack.zkConnect(), stepTimeout)
          : 0;
      if (code == 0) {
        code = gateway.replay(stack.amqpUrl(), stack.zkConnect(), stepTimeout);
      }
      stack.kill(topology);
      for (String session : gateway.sessions()) {
        topologyOptions.removeSession(session, stack.amqpUrl(), false, err);
      }
      if (code != 0) {
        err.println("stormslam: the gateway replay failed (exit " + code + ")");
        return code;
      }
    }
    gateway.finish(config);
    err.printf(Locale.ROOT, "stormslam: %d readings, %d particles, %d ScanMatcher tasks, %.1f s;"
        + " outputs in %s%n", gateway.readings().size(), config.particles(), parallelism,
        (System.nanoTime() - t0) / 1e9, files.out());
    return 0;
  }

  public static void main(String[] args) {
    System.exit(CommandLines.execute(new LocalMapCommand(), args));
  }
}
