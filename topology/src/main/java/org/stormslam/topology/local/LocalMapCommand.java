package org.stormslam.topology.local;

import java.io.PrintWriter;
import java.nio.file.Path;
import java.util.List;
import java.util.Locale;
import java.util.Map;
import java.util.concurrent.Callable;
import org.stormslam.core.cli.ConfigOptions;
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
 * {@code stormslam map INPUT}: the local runner. Starts the embedded default (ZooKeeper,
 * AMQP broker, LocalCluster — or uses the servers given), submits the topology and maps the
 * input through it with the gateway ({@link GatewayReplay}).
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

  @Mixin MapRunOptions run;

  @Option(names = "--broker", paramLabel = "URL",
      description = "a running AMQP broker (default: $STORMSLAM_BROKER_URL, else embedded)")
  String broker;

  @Option(names = "--zk", paramLabel = "CONNECT",
      description = "a running ZooKeeper (default: embedded)")
  String zk;

  @Override
  public Integer call() throws Exception {
    PrintWriter err = new PrintWriter(System.err, true);
    SlamConfig config = configOptions.effective();
    Path root = Path.of(System.getProperty("stormslam.root", ".")).toAbsolutePath();
    GatewayReplay gateway = new GatewayReplay(root, input, run, err);
    List<LaserReading> readings = gateway.prepare();
    if (broker == null) {
      broker = System.getenv("STORMSLAM_BROKER_URL");
    }
    long t0 = System.nanoTime();
    err.println("stormslam: starting " + (broker == null ? "the embedded broker" : "the broker")
        + ", " + (zk == null ? "an embedded ZooKeeper" : "ZooKeeper " + zk)
        + " and a LocalCluster");
    try (LocalStack stack = LocalStack.start(broker, zk)) {
      TopologySettings settings = new TopologySettings(stack.amqpUrl(), stack.zkConnect(), null,
          run.parallelism, config, run.stepTimeout());
      String topology = "stormslam-" + gateway.session();
      stack.submit(topology, settings, Map.of());
      err.printf(Locale.ROOT, "stormslam: topology %s with %d ScanMatcher tasks, %d particles;"
          + " replaying %s (%s)%n", topology, run.parallelism, config.particles(), input,
          run.rate);
      int code = gateway.replay(stack.amqpUrl(), stack.zkConnect(), run);
      stack.kill(topology);
      if (code != 0) {
        err.println("stormslam: the gateway replay failed (exit " + code + ")");
        return code;
      }
    }
    gateway.finish(readings, config);
    err.printf(Locale.ROOT, "stormslam: %d readings, %d particles, %d ScanMatcher tasks, %.1f s;"
        + " outputs in %s%n", readings.size(), config.particles(), run.parallelism,
        (System.nanoTime() - t0) / 1e9, run.out);
    return 0;
  }

  public static void main(String[] args) {
    System.exit(new CommandLine(new LocalMapCommand()).execute(args));
  }
}
