package org.stormslam.topology.spout;

import java.util.Map;
import java.util.concurrent.BlockingQueue;
import java.util.concurrent.LinkedBlockingQueue;
import org.apache.curator.framework.CuratorFramework;
import org.apache.curator.framework.CuratorFrameworkFactory;
import org.apache.curator.retry.ExponentialBackoffRetry;
import org.apache.storm.spout.SpoutOutputCollector;
import org.apache.storm.task.TopologyContext;
import org.apache.storm.topology.OutputFieldsDeclarer;
import org.apache.storm.topology.base.BaseRichSpout;
import org.apache.storm.tuple.Fields;
import org.apache.storm.tuple.Values;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.topology.broker.ScanSource;
import org.stormslam.topology.broker.TransportException;
import org.stormslam.topology.discovery.GatewayDirectory.Gateway;
import org.stormslam.topology.discovery.GatewayDirectory;
import org.stormslam.topology.ids.Streams;
import org.stormslam.topology.settings.TopologySettings;

/**
 * Consumes the scans of one gateway session at a time and passes the frames on unchanged
 * (the dispatcher decodes them). With ZooKeeper it finds sessions in the {@link
 * GatewayDirectory}: it serves the oldest registered gateway until its znode disappears, then
 * the next. Without, it serves the configured session, losslessly.
 */
public final class LaserScanSpout extends BaseRichSpout {

  private static final Logger LOG = LoggerFactory.getLogger(LaserScanSpout.class);

  public static final String SESSION = "session";
  public static final String RATE = "rate";
  public static final String FRAME = "frame";

  /** How often, at most, a broker that refused us is tried again. */
  private static final long RETRY_NANOS = 2_000_000_000L;

  private transient SpoutOutputCollector collector;
  private transient TopologySettings settings;
  private transient CuratorFramework zk;
  private transient GatewayDirectory directory;
  private transient BlockingQueue<byte[]> frames;
  private transient ScanSource source;
  private transient Gateway serving;
  private transient long nextAttempt;

  @Override
  public void open(Map<String, Object> conf, TopologyContext context,
      SpoutOutputCollector out) {
    this.collector = out;
    this.settings = TopologySettings.fromStormConf(conf);
    if (settings.zkConnect() != null) {
      int timeoutMs = (int) settings.stepTimeout().toMillis();
      zk = CuratorFrameworkFactory.newClient(settings.zkConnect(), timeoutMs, timeoutMs,
          new ExponentialBackoffRetry(250, 5));
      zk.start();
      directory = GatewayDirectory.watch(zk);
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

  /** Keeps serving the current session while its gateway is there, else takes the next. */
  private void follow() {
    if (serving != null && (directory == null || directory.contains(serving.session()))
        && source != null && source.isOpen()) {
      return;
    }
    if (serving != null && directory != null && !directory.contains(serving.session())) {
      LOG.info("session {} is over", serving.session());
      // its participants free what it held: task queues, checkpoints, particles
      collector.emit(Streams.ENDS, new Values(serving.session()));
      stop();
    }
    if (System.nanoTime() < nextAttempt) {
      return;
    }
    Gateway next = next();
    if (next == null) {
      return;
    }
    stop();
    frames = new LinkedBlockingQueue<>(1024);
    try {
      source = ScanSource.open(settings.amqpUrl(), next.scanQueue(), settings.stepTimeout(),
          frames);
      serving = next;
      LOG.info("serving session {} ({})", next.session(), next.rate());
    } catch (TransportException e) {
      LOG.warn("cannot serve session {}: {}", next.session(), e.getMessage());
      frames = null;
      nextAttempt = System.nanoTime() + RETRY_NANOS;
    }
  }

  private Gateway next() {
    if (directory == null) {
      String s = settings.session();
      return new Gateway(s, ScanSource.scanQueue(s), "lossless", 0);
    }
    return directory.gateways().stream().findFirst().orElse(null);
  }

  private void stop() {
    if (source != null) {
      source.close();
      source = null;
    }
    serving = null;
    frames = null;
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
