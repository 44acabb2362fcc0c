package org.stormslam.topology.spout;

import com.codahale.metrics.Gauge;
import java.util.ArrayList;
import java.util.Iterator;
import java.util.List;
import java.util.Map;
import java.util.Optional;
import java.util.concurrent.BlockingQueue;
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
import org.stormslam.topology.idle.Doorbell;
import org.stormslam.topology.idle.DoorbellHook;
import org.stormslam.topology.idle.RingingQueue;
import org.stormslam.topology.ids.Streams;
import org.stormslam.topology.settings.TopologySettings;

/**
 * Consumes the scans of up to {@link #KEY_MAX_SESSIONS} gateway sessions at once and passes the
 * frames on unchanged (the dispatcher decodes them), taking them from the sessions in turn so
 * that none waits behind another's backlog. With ZooKeeper it finds sessions in the {@link
 * GatewayDirectory}: it serves every registered gateway, the oldest registrations first when
 * more are registered than it may serve, each until its znode disappears; with the registry's
 * credentials in the worker's environment ({@link ZkDigest}) only gateways that hold them.
 * Records it ignores are the metric {@code <component>.ignored_records}. Without ZooKeeper, it
 * serves the configured session, losslessly.
 */
public final class LaserScanSpout extends BaseRichSpout {

  private static final Logger LOG = LoggerFactory.getLogger(LaserScanSpout.class);

  public static final String SESSION = "session";
  public static final String RATE = "rate";
  public static final String FRAME = "frame";

  /** How often, at most, a broker that refused us is tried again. */
  private static final long RETRY_NANOS = 2_000_000_000L;
  /** How often, at least, the gateways are looked at while scans keep coming. */
  private static final long FOLLOW_NANOS = 100_000_000L;

  /**
   * How long a gateway must stay gone before its session is ended everywhere (the topology
   * setting {@code stormslam.session.end.grace.ms}, default 10 s): a ZooKeeper hiccup that hides
   * the znode for a moment must not throw the session's particles away.
   */
  public static final String KEY_END_GRACE_MS = "stormslam.session.end.grace.ms";
  private static final long DEFAULT_END_GRACE_MS = 10_000;

  /**
   * How many sessions the topology serves at once (the topology setting
   * {@code stormslam.sessions.max}, default 4): each holds its particles' maps in every task.
   * A gateway beyond it waits, its scans in its own queue, until a session ends.
   */
  public static final String KEY_MAX_SESSIONS = "stormslam.sessions.max";
  public static final int DEFAULT_MAX_SESSIONS = 4;

  /** A session being served: its gateway, its scans as they arrive, and whether it went away. */
  private static final class Served {
    final Gateway gateway;
    /** Filled by the broker client's thread, which rings the spout's bell for each frame. */
    final BlockingQueue<byte[]> frames;
    QueueSource source;
    /** When its gateway went away (System.nanoTime), or -1 while it is registered. */
    long goneAt = -1;

    Served(Gateway gateway, Doorbell bell) {
      this.gateway = gateway;
      this.frames = new RingingQueue<>(1024, bell);
    }

    String session() {
      return gateway.session();
    }

    void closeSource() {
      if (source != null) {
        source.close();
        source = null;
      }
    }
  }

  private transient SpoutOutputCollector collector;
  /** The executor thread's bell: it waits on it while idle (DoorbellWait). */
  private transient Doorbell bell;
  private transient TopologySettings settings;
  private transient CuratorFramework zk;
  private transient GatewayDirectory directory;
  /** The sessions served, in the order they were taken (a few: found by a walk). */
  private transient List<Served> serving;
  /** Where the next turn of taking a frame starts: each session gets one in turn. */
  private transient int turn;
  private transient int maxSessions;
  private transient long nextAttempt;
  private transient long followedAt;
  private transient long endGraceNanos;

  @Override
  public void open(Map<String, Object> conf, TopologyContext context,
      SpoutOutputCollector out) {
    this.collector = out;
    // open runs on the executor's thread; idle, it sleeps until a frame comes (or 20 ms pass:
    // the directory, the retries and the end grace are looked at no less often)
    this.bell = Doorbell.hang(context.getStormId(), context.getThisTaskId(),
        DoorbellHook.LONGEST_RUNG);
    BrokerOutages.report(context);
    this.settings = TopologySettings.fromStormConf(conf);
    this.serving = new ArrayList<>();
    this.endGraceNanos = ((Number) conf.getOrDefault(KEY_END_GRACE_MS, DEFAULT_END_GRACE_MS))
        .longValue() * 1_000_000L;
    this.maxSessions = ((Number) conf.getOrDefault(KEY_MAX_SESSIONS, DEFAULT_MAX_SESSIONS))
        .intValue();
    if (maxSessions < 1) {
      throw new IllegalArgumentException(KEY_MAX_SESSIONS + " must be at least 1: " + maxSessions);
    }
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
    // the gateways are looked at whenever no scan waits, and at least every FOLLOW_NANOS
    // while scans keep coming (so that a gone one is ended and a new one taken meanwhile)
    if (!emitOne() || System.nanoTime() - followedAt >= FOLLOW_NANOS) {
      follow();
    }
  }

  /** Emits the next waiting scan, the sessions taking turns; whether there was one. */
  private boolean emitOne() {
    for (int k = 0, n = serving.size(); k < n; k++) {
      Served s = serving.get((turn + k) % n);
      byte[] frame = s.frames.poll();
      if (frame != null) {
        turn = (turn + k + 1) % n;
        collector.emit(new Values(s.session(), s.gateway.rate(), frame));
        return true;
      }
    }
    return false;
  }

  /**
   * Keeps serving each session while its gateway is there — and while it is briefly gone (a
   * ZooKeeper restart or session expiry deletes its znode until it registers again): its scans
   * are consumed on through the end grace. Then, or at once when the served sessions are as
   * many as may be and another gateway waits, the session ends; a waiting gateway is taken as
   * soon as there is room.
   */
  private void follow() {
    long now = System.nanoTime();
    followedAt = now;
    for (Iterator<Served> it = serving.iterator(); it.hasNext(); ) {
      Served s = it.next();
      if (directory != null) {
        boolean present = directory.contains(s.session());
        if (!present && s.goneAt < 0) {
          LOG.info("the gateway of session {} is gone: the session ends unless it is back"
              + " within {} ms", s.session(), endGraceNanos / 1_000_000);
          s.goneAt = now;
        } else if (present && s.goneAt >= 0) {
          LOG.info("the gateway of session {} is back after {} ms", s.session(),
              (now - s.goneAt) / 1_000_000);
          s.goneAt = -1;
          // a gateway that ended early deleted its queues and declared them again on
          // resuming: consume the new scan queue (the scans taken from the old one are kept)
          s.closeSource();
        }
      }
      if (s.goneAt >= 0 && (now - s.goneAt >= endGraceNanos || full() && anotherWaits())) {
        s.closeSource();
        it.remove();
        end(s.session());
      }
    }
    if (now < nextAttempt) {
      return;
    }
    for (Served s : serving) {
      if ((s.source == null || !s.source.isOpen()) && s.goneAt < 0 && !consume(s)) {
        return;
      }
    }
    if (full()) {
      return; // no room: the directory need not be read
    }
    for (Gateway g : waiting()) {
      if (full()) {
        return;
      }
      Served s = new Served(g, bell);
      if (!consume(s)) {
        return;
      }
      serving.add(s);
      LOG.info("serving session {} ({}){}", g.session(), g.rate(),
          serving.size() > 1 ? "; " + serving.size() + " sessions at once" : "");
    }
  }

  /** Opens (or opens again, after the broker closed it) the session's scan queue. */
  private boolean consume(Served s) {
    s.closeSource();
    try {
      s.source = QueueSource.scans(settings.amqpUrl(), s.gateway.scanQueue(),
          settings.stepTimeout(), s.frames);
      return true;
    } catch (TransportException e) {
      LOG.warn("cannot serve session {}: {}", s.session(), e.getMessage());
      nextAttempt = System.nanoTime() + RETRY_NANOS;
      return false;
    }
  }

  private boolean full() {
    return serving.size() >= maxSessions;
  }

  /** Whether a registered gateway is not served (it waits for room). */
  private boolean anotherWaits() {
    return !waiting().isEmpty();
  }

  /** The registered gateways not served, oldest registration first. */
  private List<Gateway> waiting() {
    if (directory == null) {
      String s = settings.session();
      return served(s) ? List.of()
          : List.of(new Gateway(s, QueueSource.scanQueue(s), "lossless", 0));
    }
    return directory.gateways().stream().filter(g -> !served(g.session())).toList();
  }

  private boolean served(String session) {
    return serving.stream().anyMatch(s -> s.session().equals(session));
  }

  /** The session is over: its participants free what it held (queues, checkpoints, particles). */
  private void end(String session) {
    LOG.info("session {} is over", session);
    collector.emit(Streams.ENDS, new Values(session));
  }

  private void stop() {
    serving.forEach(Served::closeSource);
    serving.clear();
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
