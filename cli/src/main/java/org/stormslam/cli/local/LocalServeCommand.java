package org.stormslam.cli.local;

import java.io.PrintWriter;
import java.util.Locale;
import java.util.Map;
import java.util.concurrent.Callable;
import java.util.concurrent.CountDownLatch;
import java.util.concurrent.TimeUnit;
import org.stormslam.cli.CommandLines;
import org.stormslam.cli.ConfigOptions;
import org.stormslam.cli.TopologyOptions;
import org.stormslam.cli.UsageException;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.topology.local.LocalStack;
import org.stormslam.topology.settings.TopologySettings;
import picocli.CommandLine.Command;
import picocli.CommandLine.Mixin;
import picocli.CommandLine.Option;

/**
 * {@code stormslam serve}: the topology in local mode, long-lived — one LocalCluster that maps
 * every session a gateway registers, one after another, until it is stopped (SIGTERM, Ctrl-C)
 * or {@code --for} seconds have passed. What a soak ({@code tools/soak.sh}) runs sessions
 * through, and a local "cloud" to point gateways and robots at. It needs running servers: the
 * embedded broker's generated password would stay inside this JVM, out of the gateways' reach.
 */
@Command(
    name = "serve",
    mixinStandardHelpOptions = true,
    description = "Run the topology in local mode and map every session a gateway registers,"
        + " until stopped (SIGTERM, Ctrl-C) or --for seconds have passed.")
public final class LocalServeCommand implements Callable<Integer> {

  /** How long a stop may take: the topology's kill (30 s at most) and the cluster's close. */
  private static final long STOP_SECONDS = 60;

  @Mixin ConfigOptions configOptions;

  @Mixin TopologyOptions topologyOptions;

  @Option(names = "--broker", paramLabel = "URL",
      description = "the running AMQP broker the gateways use (default: $STORMSLAM_BROKER_URL)")
  String broker;

  @Option(names = "--for", paramLabel = "SECONDS", defaultValue = "0",
      description = "stop after this long; 0: until stopped (default)")
  long seconds;

  @Override
  public Integer call() throws Exception {
    PrintWriter err = new PrintWriter(System.err, true);
    String url = broker != null ? broker : System.getenv("STORMSLAM_BROKER_URL");
    if (url == null || url.isBlank()) {
      throw new UsageException("serve needs a running broker: --broker URL or"
          + " STORMSLAM_BROKER_URL (an embedded one's password would not reach the gateways)");
    }
    if (topologyOptions.zk() == null) {
      throw new UsageException("serve needs a running ZooKeeper, where the gateways register:"
          + " --zk CONNECT");
    }
    if (seconds < 0) {
      throw new UsageException("--for " + seconds + ": expected 0 or more seconds");
    }
    SlamConfig config = configOptions.effective();
    topologyOptions.settings(TopologySettings.BROKER_FROM_WORKER_ENVIRONMENT, null, "check",
        config);
    Map<String, Object> conf = topologyOptions.stormConf(false);
    CountDownLatch stop = new CountDownLatch(1);
    CountDownLatch stopped = new CountDownLatch(1);
    // on SIGTERM the JVM ends when its hooks have: this one waits for the orderly stop below
    Thread hook = new Thread(() -> {
      stop.countDown();
      try {
        stopped.await(STOP_SECONDS, TimeUnit.SECONDS);
      } catch (InterruptedException e) {
        Thread.currentThread().interrupt();
      }
    }, "stormslam-serve-stop");
    Runtime.getRuntime().addShutdownHook(hook);
    try (LocalStack stack = LocalStack.start(url, topologyOptions.zk())) {
      TopologySettings settings =
          topologyOptions.settings(stack.amqpUrl(), stack.zkConnect(), null, config);
      String topology = "stormslam-serve-" + ProcessHandle.current().pid();
      stack.submit(topology, settings, conf);
      err.printf(Locale.ROOT, "stormslam: serving (topology %s, %d ScanMatcher tasks, %d"
          + " particles, pid %d): gateways replay with --broker URL --zk %s%n", topology,
          topologyOptions.parallelism(), config.particles(), ProcessHandle.current().pid(),
          stack.zkConnect());
      if (seconds > 0) {
        stop.await(seconds, TimeUnit.SECONDS);
      } else {
        stop.await();
      }
      err.println("stormslam: stopping");
      stack.kill(topology);
    } finally {
      stopped.countDown();
    }
    if (stop.getCount() > 0) {
      Runtime.getRuntime().removeShutdownHook(hook); // --for ended it, not a signal
    }
    return 0;
  }

  public static void main(String[] args) {
    System.exit(CommandLines.execute(new LocalServeCommand(), args));
  }
}
