package org.stormslam.cli;

import java.io.PrintWriter;
import java.net.URI;
import java.time.Duration;
import java.util.HashMap;
import java.util.Map;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.topology.bolts.DispatcherBolt;
import org.stormslam.topology.broker.TransportException;
import org.stormslam.topology.checkpoint.CheckpointException;
import org.stormslam.topology.checkpoint.Checkpoints;
import org.stormslam.topology.checkpoint.RedisCheckpointStore;
import org.stormslam.topology.settings.TopologySettings;
import org.stormslam.topology.spout.LaserScanSpout;
import org.stormslam.topology.transport.AmqpParticleTransport;
import picocli.CommandLine.Option;

/**
 * The topology's options, declared once for every command that starts one: {@code map} (local
 * mode) and {@code SubmitTopology} (a Storm cluster).
 *
 * <p>{@code --parallelism} defaults to 2 everywhere: the paper's smallest distributed run, what
 * the demo and the README's figures use, and what the two cores of a small machine can give
 * (1 would be the serial filter with the topology's overhead). {@code --step-timeout} is whole
 * seconds, default {@link TopologySettings#DEFAULT_STEP_TIMEOUT}. The checkpoint store's default
 * is the command's: {@code memory} in local mode (one JVM), {@code redis} on a cluster (a store
 * that outlives the workers).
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

  @Option(names = "--sessions", paramLabel = "N",
      defaultValue = "" + LaserScanSpout.DEFAULT_MAX_SESSIONS,
      description = "sessions served at once, each with its own filter in every task; a gateway"
          + " beyond them waits, its scans in its own queue, until one ends"
          + " (default: ${DEFAULT-VALUE})")
  int sessions;

  @Option(names = "--max-scan-rate", paramLabel = "SCANS",
      defaultValue = "" + DispatcherBolt.DEFAULT_MAX_SCAN_RATE,
      description = "the most scans a second one session may send; the ones beyond are refused"
          + " (scan_rate) (default: ${DEFAULT-VALUE})")
  int maxScanRate;

  @Option(names = "--zk", paramLabel = "CONNECT",
      description = "a running ZooKeeper, e.g. 127.0.0.1:2181 (map: default embedded; submit:"
          + " where gateways register)")
  String zk;

  @Option(names = "--checkpoint-interval", paramLabel = "K",
      defaultValue = "" + Checkpoints.DEFAULT_INTERVAL,
      description = "checkpoint the filter after every K-th step: a task that stops answering"
          + " then costs a rewind, not the result; 0: no checkpoints (its particles are"
          + " dropped) (default: ${DEFAULT-VALUE})")
  int checkpointInterval;

  @Option(names = "--checkpoint-store", paramLabel = "memory|redis|none",
      description = "where checkpoints are kept (default: memory in local mode, redis on a"
          + " cluster)")
  String checkpointStore;

  @Option(names = "--checkpoint-redis", paramLabel = "URL",
      description = "the Redis of --checkpoint-store redis, redis://[:PASSWORD@]HOST:PORT/DB"
          + " (default: $STORMSLAM_REDIS_URL, else " + Checkpoints.DEFAULT_REDIS_URL
          + "; on a cluster each worker's $STORMSLAM_REDIS_URL, and no password here)")
  String checkpointRedis;

  public int parallelism() {
    return parallelism;
  }

  public int stepTimeoutSeconds() {
    return stepTimeoutSeconds;
  }

  public String zk() {
    return zk;
  }

  /**
   * The topology's checkpoint configuration ({@link Checkpoints} keys), checked: local mode
   * ({@code cluster} false) defaults to the JVM's store and reads the Redis URL here; a cluster
   * defaults to Redis and leaves the URL to each worker's {@code STORMSLAM_REDIS_URL} unless
   * one without a password is given (Nimbus stores and logs the configuration).
   */
  Map<String, Object> checkpointConf(boolean cluster) {
    if (checkpointInterval < 0) {
      throw new UsageException("--checkpoint-interval " + checkpointInterval + ": 0 or more");
    }
    String store = store(cluster);
    if (!store.equals("memory") && !store.equals("redis") && !store.equals("none")) {
      throw new UsageException("--checkpoint-store " + store + ": memory, redis or none");
    }
    Map<String, Object> conf = new HashMap<>();
    if (checkpointInterval == 0 || store.equals("none")) {
      conf.put(Checkpoints.KEY_STORE, "none");
      return conf;
    }
    conf.put(Checkpoints.KEY_STORE, store);
    conf.put(Checkpoints.KEY_INTERVAL, checkpointInterval);
    if (store.equals("redis")) {
      conf.put(Checkpoints.KEY_REDIS_URL, redisUrl(cluster));
    }
    return conf;
  }

  private String store(boolean cluster) {
    return checkpointStore != null ? checkpointStore : cluster ? "redis" : "memory";
  }

  private String redisUrl(boolean cluster) {
    String url = checkpointRedis;
    if (url == null) {
      String env = System.getenv("STORMSLAM_REDIS_URL");
      url = cluster ? Checkpoints.REDIS_FROM_WORKER_ENVIRONMENT
          : env != null && !env.isBlank() ? env : Checkpoints.DEFAULT_REDIS_URL;
    }
    if (url.startsWith("env:")) {
      return url;
    }
    try {
      RedisCheckpointStore.checkUrl(url);
    } catch (IllegalArgumentException e) {
      throw new UsageException("--checkpoint-redis: " + e.getMessage());
    }
    if (cluster && URI.create(url).getUserInfo() != null) {
      throw new UsageException("--checkpoint-redis: no password on a cluster (Nimbus would"
          + " keep it): start the supervisors with STORMSLAM_REDIS_URL instead");
    }
    return url;
  }

  /**
   * Removes what the topology held of {@code session} once it is killed — which comes before
   * the session's end (the spout's, after the end grace) could remove it: its task queues and
   * exchange on the broker at {@code amqpUrl}, and its checkpoints in Redis when they are kept
   * there. This process reaches Redis at {@code --checkpoint-redis}, else
   * {@code $STORMSLAM_REDIS_URL}, else the default. A failure is one line on {@code err}: the
   * checkpoints expire anyway.
   */
  public void removeSession(String session, String amqpUrl, boolean cluster, PrintWriter err) {
    Duration timeout = Duration.ofSeconds(stepTimeoutSeconds);
    try {
      AmqpParticleTransport.deleteLeftovers(amqpUrl, session, parallelism, timeout);
    } catch (TransportException e) {
      err.println("stormslam: the session's task queues stay on the broker: " + e.getMessage());
    }
    removeCheckpoints(session, cluster, err);
  }

  private void removeCheckpoints(String session, boolean cluster, PrintWriter err) {
    if (!store(cluster).equals("redis") || checkpointInterval == 0) {
      return;
    }
    String env = System.getenv("STORMSLAM_REDIS_URL");
    String url = checkpointRedis != null ? checkpointRedis
        : env != null && !env.isBlank() ? env : Checkpoints.DEFAULT_REDIS_URL;
    try {
      RedisCheckpointStore.of(url, Duration.ofSeconds(stepTimeoutSeconds)).deleteSession(session);
    } catch (CheckpointException | IllegalArgumentException e) {
      err.println("stormslam: the session's checkpoints stay until they expire ("
          + RedisCheckpointStore.SESSION_TTL.toHours() + " h): " + e.getMessage());
    }
  }

  /**
   * The Storm configuration these options add to the topology's: the checkpoints
   * ({@link #checkpointConf}), how long a gone gateway's session is kept and how many sessions
   * are served at once, and how fast one may send.
   */
  public Map<String, Object> stormConf(boolean cluster) {
    if (sessionGraceSeconds < 0) {
      throw new UsageException("--session-grace " + sessionGraceSeconds + ": 0 or more");
    }
    if (sessions < 1) {
      throw new UsageException("--sessions " + sessions + ": at least 1");
    }
    if (maxScanRate < 1) {
      throw new UsageException("--max-scan-rate " + maxScanRate + ": at least 1");
    }
    Map<String, Object> conf = checkpointConf(cluster);
    conf.put(LaserScanSpout.KEY_END_GRACE_MS, sessionGraceSeconds * 1000L);
    conf.put(LaserScanSpout.KEY_MAX_SESSIONS, sessions);
    conf.put(DispatcherBolt.KEY_MAX_SCAN_RATE, maxScanRate);
    return conf;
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
