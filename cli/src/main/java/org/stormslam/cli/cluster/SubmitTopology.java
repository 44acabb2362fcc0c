package org.stormslam.cli.cluster;

import java.util.Map;
import java.util.concurrent.Callable;
import org.apache.storm.Config;
import org.apache.storm.StormSubmitter;
import org.apache.storm.generated.AlreadyAliveException;
import org.apache.storm.generated.AuthorizationException;
import org.apache.storm.generated.InvalidTopologyException;
import org.apache.storm.utils.NimbusClient;
import org.apache.storm.utils.Utils;
import org.stormslam.cli.ConfigOptions;
import org.stormslam.cli.TopologyOptions;
import org.stormslam.cli.UsageException;
import org.stormslam.core.config.ConfigException;
import org.stormslam.topology.SlamTopology;
import org.stormslam.topology.settings.TopologySettings;
import picocli.CommandLine;
import picocli.CommandLine.Command;
import picocli.CommandLine.Mixin;
import picocli.CommandLine.Option;

/**
 * The cluster client's entry point: builds the topology from a GMapping parameter file and
 * submits it to the Nimbus of the Storm configuration on the classpath ({@code storm.yaml}).
 * The broker URL carries credentials, so it comes from {@value #BROKER_URL_ENV} only and is
 * never printed; it is not put into the topology's configuration either: each worker reads it
 * from the same variable in its own environment (the supervisors must be started with it). Exit codes: 0 submitted, 1 refused by Nimbus, 2 bad arguments or environment.
 */
@Command(
    name = "SubmitTopology",
    mixinStandardHelpOptions = true,
    description = {"Submit the stormslam topology to a Storm cluster: run with Storm's client"
        + " classpath, the shaded topology jar and cli-VERSION-submit.jar on the classpath and"
        + " -Dstorm.jar=TOPOLOGY-JAR (docs/cluster.md).",
        "The broker URL (amqp://USER:PASSWORD@HOST:PORT/VHOST) is read from "
        + SubmitTopology.BROKER_URL_ENV + ", here and in every worker (start the supervisors"
        + " with it)."})
public final class SubmitTopology implements Callable<Integer> {

  public static final String BROKER_URL_ENV = "STORMSLAM_BROKER_URL";

  @Option(names = "--name", required = true, paramLabel = "NAME", description = "topology name")
  String name;

  @Mixin ConfigOptions configOptions;

  @Mixin TopologyOptions topologyOptions;

  @Option(names = "--workers", paramLabel = "W", defaultValue = "1",
      description = "worker processes (default: ${DEFAULT-VALUE})")
  int workers;

  @Option(names = "--session", paramLabel = "ID",
      description = "serve this one session (default: every gateway registered in ZooKeeper)")
  String session;

  public static void main(String[] args) {
    System.exit(new CommandLine(new SubmitTopology()).execute(args));
  }

  @Override
  public Integer call() {
    String problem = environmentProblem();
    if (problem != null) {
      return fail(2, problem);
    }
    if (workers < 1) {
      return fail(2, "--workers must be ≥ 1: " + workers);
    }
    TopologySettings settings;
    Map<String, Object> extra;
    try {
      extra = topologyOptions.stormConf(true);
      // the workers read the URL from their own environment: the credentials stay out of the
      // topology configuration, which Nimbus stores and logs
      settings = topologyOptions.settings(TopologySettings.BROKER_FROM_WORKER_ENVIRONMENT,
          topologyOptions.zk(), session, configOptions.effective());
    } catch (ConfigException | IllegalArgumentException | UsageException e) {
      return fail(2, e.getMessage());
    }
    int code = submit(name, settings, workers, extra);
    if (code == 0) {
      System.out.printf("submitted %s: %d ScanMatcher task(s) on %d worker(s), %d particles, %s%n",
          name, settings.scanMatchers(), workers, settings.slam().particles(),
          session != null ? "session " + session
              : "gateways discovered in ZooKeeper " + settings.zkConnect());
    }
    return code;
  }

  /** What keeps a submission from this process, or null: the broker URL and the jar. */
  static String environmentProblem() {
    String url = System.getenv(BROKER_URL_ENV);
    if (url == null || url.isBlank()) {
      return "set " + BROKER_URL_ENV + " to the broker's URL"
          + " (amqp://USER:PASSWORD@HOST:PORT/VHOST)";
    }
    if (!url.startsWith("amqp://") && !url.startsWith("amqps://")) {
      return BROKER_URL_ENV + " is not an amqp:// or amqps:// URL";
    }
    if (System.getProperty("storm.jar") == null) {
      return "no topology jar to upload: run through `storm jar`"
          + " or give -Dstorm.jar=topology-VERSION-storm.jar";
    }
    return null;
  }

  /**
   * Submits the topology of {@code settings} as {@code name} on {@code workers} worker
   * processes to the configured Nimbus, with {@code extra} in its configuration: 0 submitted,
   * 1 refused (the reason on stderr).
   */
  static int submit(String name, TopologySettings settings, int workers,
      Map<String, Object> extra) {
    Config conf = SlamTopology.config(settings);
    conf.setNumWorkers(workers);
    conf.putAll(extra);
    try {
      if (!nameAvailable(name)) {
        return fail(1, "a topology named '" + name + "' is already running (or the name is"
            + " not allowed); kill it first");
      }
      StormSubmitter.submitTopology(name, conf, SlamTopology.build(settings));
    } catch (AlreadyAliveException e) {
      return fail(1, "a topology named '" + name + "' is already running; kill it first");
    } catch (InvalidTopologyException e) {
      return fail(1, "Nimbus refused the topology: " + e.get_msg());
    } catch (AuthorizationException e) {
      return fail(1, "not authorized to submit: " + e.get_msg());
    } catch (Exception e) {
      // Nimbus unreachable, upload failed: Storm wraps these in RuntimeException
      return fail(1, "submission failed: " + e);
    }
    return 0;
  }

  private static boolean nameAvailable(String name) throws Exception {
    try (NimbusClient client = NimbusClient.getConfiguredClient(Utils.readStormConfig(), 10_000)) {
      return client.getClient().isTopologyNameAllowed(name);
    }
  }

  private static int fail(int code, String message) {
    System.err.println("SubmitTopology: " + message);
    return code;
  }
}
