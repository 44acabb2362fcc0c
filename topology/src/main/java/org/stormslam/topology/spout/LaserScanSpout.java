package org.stormslam.topology.spout;

import com.codahale.metrics.Gauge;
import java.util.Map;
import java.util.Optional;
import java.util.concurrent.BlockingQueue;
import java.util.concurrent.LinkedBlockingQueue;
import org.apache.curator.framework.CuratorFramework;
import org.apache.curator.retry.ExponentialBackoffRetry;
import org.apache.storm.spout.SpoutOutputCollector;
import org.apache.storm.task.TopologyContext;
import org.apache.storm.topology.OutputFieldsDeclarer;
import org.apache.storm.topology.base.BaseRichSpout;
import org.apache.storm.tuple.Fields;
import org.apache.storm.tuple.Values;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.topology.broker.BrokerOutages;
import org.stormslam.topology.broker.QueueSource;
import org.stormslam.topology.broker.TransportException;
import org.stormslam.topology.discovery.GatewayDirectory.Gateway;
import org.stormslam.topology.discovery.GatewayDirectory;
import org.stormslam.topology.discovery.ZkDigest;
import org.stormslam.topology.ids.Streams;
import org.stormslam.topology.settings.TopologySettings;

/**
 * Consumes the scans of one gateway session at a time and passes the frames on unchanged
 * (the dispatcher decodes them). With ZooKeeper it finds sessions in the {@link
 * GatewayDirectory}: it serves the oldest registered gateway until its znode disappears, then
 * the next; with the registry's credentials in the worker's environment ({@link ZkDigest}) only
 * gateways that hold them. Records it ignores are the metric {@code <component>.ignored_records}.
 * Without ZooKeeper, it serves the configured session, losslessly.
 */
public final class LaserScanSpout extends BaseRichSpout {

  private static final Logger LOG = LoggerFactory.getLogger(LaserScanSpout.class);

  public static final String SESSION = "session";
  public static final String RATE = "rate";
  public static final String FRAME = "frame";

  /** How often, at most, a broker that refused us is tried again. */
  private static final long RETRY_NANOS = 2_000_000_000L;

  /**
   * How long a gateway must stay gone before its session is ended everywhere (the topology
   * setting {@code stormslam.session.end.grace.ms}, default 10 s): a ZooKeeper hiccup that hides
   * the znode for a moment must not throw the session's particles away.
   */
  public static final String KEY_END_GRACE_MS = "stormslam.session.end.grace.ms";
  private static final long DEFAULT_END_GRACE_MS = 10_000;

  private transient SpoutOutputCollector collector;
  private transient TopologySettings settings;
  private transient CuratorFramework zk;
  private transient GatewayDirectory directory;
  private transient BlockingQueue<byte[]> frames;
  private transient QueueSource source;
  private transient Gateway serving;
  private transient long nextAttempt;
  private transient long endGraceNanos;
  /** A session whose gateway went away, and when: ended once the grace has passed. */
  private transient String ending;
  private transient long goneAt;

  @Override
  public void open(Map<String, Object> conf, TopologyContext context,
      SpoutOutputCollector out) {
    this.collector = out;
    BrokerOutages.report(context);
    this.settings = TopologySettings.fromStormConf(conf);
    this.endGraceNanos = ((Number) conf.getOrDefault(KEY_END_GRACE_MS, DEFAULT_END_GRACE_MS))
        .longValue() * 1_000_000L;
    if (settings.zkConnect() != null) {
      int timeoutMs = (int) settings.stepTimeout().toMillis();
      Optional<ZkDigest> digest = ZkDigest.fromEnvironment();
      zk = GatewayDirectory.client(settings.zkConnect(), timeoutMs,
          new ExponentialBackoffRetry(250, 5), digest);
      zk.start();
      directory = GatewayDirectory.watch(zk, digest);
      context.registerGauge(context.getThisComponentId() + ".ignored_records",
          (Gauge<Long>) directory::ignored);
      digest.ifPresent(d -> LOG.info("gateway discovery: only records made with the registry's"
          + " credentials (user {}) count", d.user()));
    }
  }

  @Override
  public void nextTuple() {
    if (frames != null) {
      byte[] frame = frames.poll();
      if (frame != null) {
        collector.emit(new Values(serving.session(), serving.rate(), frame));
        return;
      }
    }
    follow();
  }

  /**
   * Keeps serving the current session while its gateway is there — and while it is briefly
   * gone (a ZooKeeper restart or session expiry deletes its znode until it registers again):
   * its scans are consumed on through the end grace. Then, or at once when another gateway
   * waits, the session ends and the next is taken.
   */
  private void follow() {
    long now = System.nanoTime();
    if (serving != null && directory != null) {
      boolean present = directory.contains(serving.session());
      if (!present && ending == null) {
        LOG.info("the gateway of session {} is gone: the session ends unless it is back within"
            + " {} ms", serving.session(), endGraceNanos / 1_000_000);
        ending = serving.session();
        goneAt = now;
      } else if (present && serving.session().equals(ending)) {
        LOG.info("the gateway of session {} is back after {} ms", ending,
            (now - goneAt) / 1_000_000);
        ending = null;
        // a gateway that ended early deleted its queues and declared them again on resuming:
        // consume the new scan queue (the scans taken from the old one are kept)
        closeSource();
      }
    }
    if (ending != null && (now - goneAt >= endGraceNanos || anotherWaits())) {
      stop();
      end();
    }
    if (serving != null && source != null && source.isOpen()) {
      return;
    }
    if (now < nextAttempt) {
      return;
    }
    Gateway next = next();
    if (next == null) {
      return;
    }
    if (next.session().equals(ending)) {
      ending = null;
    }
    BlockingQueue<byte[]> taken =
        serving != null && serving.session().equals(next.session()) ? frames : null;
    stop();
    frames = taken != null ? taken : new LinkedBlockingQueue<>(1024);
    try {
      source = QueueSource.scans(settings.amqpUrl(), next.scanQueue(), settings.stepTimeout(),
          frames);
      serving = next;
      LOG.info("serving session {} ({})", next.session(), next.rate());
    } catch (TransportException e) {
      LOG.warn("cannot serve session {}: {}", next.session(), e.getMessage());
      frames = null;
      nextAttempt = System.nanoTime() + RETRY_NANOS;
    }
  }

  /** Whether a gateway other than the one that went away is registered. */
  private boolean anotherWaits() {
    return directory.gateways().stream().anyMatch(g -> !g.session().equals(ending));
  }

  /** The session is over: its participants free what it held (queues, checkpoints, particles). */
  private void end() {
    LOG.info("session {} is over", ending);
    collector.emit(Streams.ENDS, new Values(ending));
    ending = null;
  }

  private Gateway next() {
    if (directory == null) {
      String s = settings.session();
      return new Gateway(s, QueueSource.scanQueue(s), "lossless", 0);
    }
    return directory.gateways().stream().findFirst().orElse(null);
  }

  private void stop() {
    closeSource();
    serving = null;
    frames = null;
  }

  private void closeSource() {
    if (source != null) {
      source.close();
      source = null;
    }
  }

  /** A deactivated (or dying) topology stops consuming: another may serve the session. */
  @Override
  public void deactivate() {
    stop();
  }

  @Override
  public void close() {
    stop();
    if (directory != null) {
      directory.close();
    }
    if (zk != null) {
      zk.close();
    }
  }

  @Override
  public void declareOutputFields(OutputFieldsDeclarer d) {
    d.declare(new Fields(SESSION, RATE, FRAME));
    d.declareStream(Streams.ENDS, new Fields(SESSION));
  }
}
