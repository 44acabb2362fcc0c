package org.stormslam.cli;

import java.time.Duration;
import java.util.Map;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.topology.settings.TopologySettings;
import org.stormslam.topology.spout.LaserScanSpout;
import picocli.CommandLine.Option;

/**
 * The topology's options, declared once for every command that starts one: {@code map} (local
 * mode) and {@code SubmitTopology} (a Storm cluster).
 *
 * <p>{@code --parallelism} defaults to 2 everywhere: the paper's smallest distributed run, what
 * the demo and the README's figures use, and what the two cores of a small machine can give
 * (1 would be the serial filter with the topology's overhead). {@code --step-timeout} is whole
 * seconds, default {@link TopologySettings#DEFAULT_STEP_TIMEOUT}.
 */
public final class TopologyOptions {

  @Option(names = "--parallelism", paramLabel = "P", defaultValue = "2",
      description = "ScanMatcher tasks (default: ${DEFAULT-VALUE})")
  int parallelism;

  @Option(names = "--step-timeout", paramLabel = "SECONDS", defaultValue = "10",
      description = "longest wait of any step phase (default: ${DEFAULT-VALUE})")
  int stepTimeoutSeconds;

  @Option(names = "--session-grace", paramLabel = "SECONDS", defaultValue = "10",
      description = "how long a session's gateway may be away (gone from ZooKeeper) before the"
          + " topology ends the session and drops its particles; a gateway restarted with"
          + " --resume within it goes on with the same filter (default: ${DEFAULT-VALUE})")
  int sessionGraceSeconds;

  @Option(names = "--zk", paramLabel = "CONNECT",
      description = "a running ZooKeeper, e.g. 127.0.0.1:2181 (map: default embedded; submit:"
          + " where gateways register)")
  String zk;

  public int parallelism() {
    return parallelism;
  }

  public int stepTimeoutSeconds() {
    return stepTimeoutSeconds;
  }

  public String zk() {
    return zk;
  }

  /** The Storm configuration these options add to the topology's. */
  public Map<String, Object> stormConf() {
    if (sessionGraceSeconds < 0) {
      throw new UsageException("--session-grace " + sessionGraceSeconds + ": 0 or more");
    }
    return Map.of(LaserScanSpout.KEY_END_GRACE_MS, sessionGraceSeconds * 1000L);
  }

  /** The settings of a topology with these options (validated: an IllegalArgumentException). */
  public TopologySettings settings(String amqpUrl, String zkConnect, String session,
      SlamConfig slam) {
    if (stepTimeoutSeconds < 1) {
      throw new UsageException("--step-timeout " + stepTimeoutSeconds + ": at least 1 second");
    }
    return new TopologySettings(amqpUrl, zkConnect, session, parallelism, slam,
        Duration.ofSeconds(stepTimeoutSeconds));
  }
}
