package org.stormslam.topology.settings;

import java.time.Duration;
import java.util.HashMap;
import java.util.LinkedHashMap;
import java.util.Map;
import java.util.Objects;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.config.SlamConfigLoader;
import org.stormslam.topology.messages.MessageChecks;

/**
 * What a stormslam topology needs to know, carried in the Storm configuration under
 * {@code stormslam.*} keys (JSON-friendly values only) so that every worker reads the same.
 *
 * @param amqpUrl the broker of reassignment and replies (credentials included; never logged),
 *     or {@code env:NAME}: the URL is then read from environment variable NAME in each worker,
 *     so that the credentials are not in the topology's configuration (Nimbus stores and logs
 *     that)
 * @param zkConnect ZooKeeper of gateway discovery, or null to serve {@code session} only
 * @param session the one session to serve, or null to take sessions as gateways register
 * @param scanMatchers the ScanMatcher parallelism p
 * @param stepTimeout the longest any step phase waits for a message before its recovery
 */
public record TopologySettings(
    String amqpUrl,
    String zkConnect,
    String session,
    int scanMatchers,
    SlamConfig slam,
    Duration stepTimeout) {

  public static final String KEY_AMQP_URL = "stormslam.amqp.url";
  public static final String KEY_ZK_CONNECT = "stormslam.zk.connect";
  public static final String KEY_SESSION = "stormslam.session";
  public static final String KEY_SCAN_MATCHERS = "stormslam.scanmatchers";
  public static final String KEY_STEP_TIMEOUT_MS = "stormslam.step.timeout.ms";
  public static final String KEY_SLAM = "stormslam.slam";

  public static final Duration DEFAULT_STEP_TIMEOUT = Duration.ofSeconds(10);

  /** The broker URL as {@code STORMSLAM_BROKER_URL} in each worker's environment. */
  public static final String BROKER_FROM_WORKER_ENVIRONMENT = "env:STORMSLAM_BROKER_URL";

  public TopologySettings {
    Objects.requireNonNull(amqpUrl, "amqpUrl");
    if (zkConnect == null && session == null) {
      throw new IllegalArgumentException("without ZooKeeper the topology needs a session id");
    }
    if (session != null) {
      MessageChecks.session(session);
    }
    if (scanMatchers < 1) {
      throw new IllegalArgumentException("ScanMatcher parallelism must be ≥ 1: " + scanMatchers);
    }
    slam = slam.validated();
    if (scanMatchers > slam.particles()) {
      throw new IllegalArgumentException(scanMatchers + " ScanMatcher tasks for "
          + slam.particles() + " particles: every task needs at least one");
    }
    if (stepTimeout.isNegative() || stepTimeout.isZero()) {
      throw new IllegalArgumentException("step timeout must be positive: " + stepTimeout);
    }
  }

  /** The entries to put into the topology's Storm configuration. */
  public Map<String, Object> toStormConf() {
    Map<String, Object> conf = new HashMap<>();
    conf.put(KEY_AMQP_URL, amqpUrl);
    if (zkConnect != null) {
      conf.put(KEY_ZK_CONNECT, zkConnect);
    }
    if (session != null) {
      conf.put(KEY_SESSION, session);
    }
    conf.put(KEY_SCAN_MATCHERS, scanMatchers);
    conf.put(KEY_STEP_TIMEOUT_MS, stepTimeout.toMillis());
    Map<String, Object> parameters = new LinkedHashMap<>();
    slam.asMap().forEach((p, v) -> {
      if (!Double.isNaN(v)) {
        parameters.put(p.name(), v);
      }
    });
    conf.put(KEY_SLAM, parameters);
    return conf;
  }

  /** Reads back what {@link #toStormConf} wrote (a bolt's {@code prepare}). */
  public static TopologySettings fromStormConf(Map<String, Object> conf) {
    Object parameters = conf.get(KEY_SLAM);
    if (!(parameters instanceof Map<?, ?> map)) {
      throw new IllegalArgumentException(KEY_SLAM + " is missing from the topology configuration");
    }
    Map<String, Object> values = new LinkedHashMap<>();
    map.forEach((k, v) -> values.put(String.valueOf(k), v));
    SlamConfig slam = SlamConfigLoader.apply(SlamConfig.defaults(), values, KEY_SLAM);
    return new TopologySettings(
        resolve(required(conf, KEY_AMQP_URL), "broker URL"),
        (String) conf.get(KEY_ZK_CONNECT),
        (String) conf.get(KEY_SESSION),
        ((Number) Objects.requireNonNull(conf.get(KEY_SCAN_MATCHERS), KEY_SCAN_MATCHERS)).intValue(),
        slam,
        Duration.ofMillis(((Number) conf.getOrDefault(KEY_STEP_TIMEOUT_MS,
            DEFAULT_STEP_TIMEOUT.toMillis())).longValue()));
  }

  /**
   * An {@code env:NAME} URL is looked up in this process's environment; any other is returned
   * as it is. {@code what} names the URL in the error.
   */
  public static String resolve(String url, String what) {
    if (!url.startsWith("env:")) {
      return url;
    }
    String name = url.substring(4);
    String value = System.getenv(name);
    if (value == null || value.isBlank()) {
      throw new IllegalStateException("the " + what + " is to come from environment variable "
          + name + ", which this worker does not have (set it where the supervisors start)");
    }
    return value;
  }

  private static String required(Map<String, Object> conf, String key) {
    Object v = conf.get(key);
    if (!(v instanceof String s) || s.isBlank()) {
      throw new IllegalArgumentException(key + " is missing from the topology configuration");
    }
    return s;
  }

  @Override
  public String toString() {
    // the URL carries the broker's password
    return "TopologySettings[session=" + session + ", zk=" + zkConnect + ", scanMatchers="
        + scanMatchers + ", particles=" + slam.particles() + ", stepTimeout=" + stepTimeout + "]";
  }
}
