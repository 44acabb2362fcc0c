package org.stormslam.topology.local;

import java.util.HashMap;
import java.util.List;
import java.util.Map;
import org.apache.curator.test.TestingServer;
import org.apache.storm.Config;
import org.apache.storm.LocalCluster;
import org.apache.storm.generated.KillOptions;
import org.apache.storm.generated.TopologySummary;
import org.apache.storm.utils.Utils;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.topology.SlamTopology;
import org.stormslam.topology.broker.EmbeddedBroker;
import org.stormslam.topology.checkpoint.Checkpoints;
import org.stormslam.topology.settings.TopologySettings;

/**
 * The embedded default in one JVM: ZooKeeper (Curator's TestingServer, loopback), an AMQP
 * broker (Qpid Broker-J, loopback) and Storm's LocalCluster using that ZooKeeper — or, for
 * either service, a real server given by URL / connect string. In an external ZooKeeper the
 * run's Storm keeps its znodes under a root of its own ({@link LocalZkRoot}), deleted when the
 * stack closes, also after a failure. Closes what it started.
 */
public final class LocalStack implements AutoCloseable {

  private static final Logger LOG = LoggerFactory.getLogger(LocalStack.class);

  private final TestingServer zkServer;
  private final EmbeddedBroker broker;
  private final String amqpUrl;
  private final String zkConnect;
  private final LocalZkRoot zkRoot;
  private final LocalCluster cluster;

  private LocalStack(TestingServer zkServer, LocalZkRoot zkRoot, EmbeddedBroker broker,
      String amqpUrl, String zkConnect, LocalCluster cluster) {
    this.zkServer = zkServer;
    this.zkRoot = zkRoot;
    this.broker = broker;
    this.amqpUrl = amqpUrl;
    this.zkConnect = zkConnect;
    this.cluster = cluster;
  }

  /**
   * @param amqpUrl a running broker, or null for the embedded one
   * @param zkConnect a running ZooKeeper ({@code host:port}), or null for an embedded one
   */
  public static LocalStack start(String amqpUrl, String zkConnect) throws Exception {
    TestingServer zk = null;
    LocalZkRoot root = null;
    EmbeddedBroker broker = null;
    try {
      if (zkConnect == null) {
        zk = new TestingServer(true);
        zkConnect = "127.0.0.1:" + zk.getPort();
      } else {
        root = LocalZkRoot.create(zkConnect);
      }
      if (amqpUrl == null) {
        broker = EmbeddedBroker.start();
        amqpUrl = broker.amqpUrl();
      }
      String[] hostPort = zkConnect.split(",")[0].split(":");
      Map<String, Object> daemon = new HashMap<>();
      daemon.put(Config.STORM_ZOOKEEPER_SERVERS, List.of(hostPort[0]));
      daemon.put(Config.STORM_ZOOKEEPER_PORT,
          hostPort.length > 1 ? Integer.parseInt(hostPort[1]) : 2181);
      if (root != null) {
        daemon.put(Config.STORM_ZOOKEEPER_ROOT, root.path());
      }
      daemon.put(Config.SUPERVISOR_WORKER_SHUTDOWN_SLEEP_SECS, 0);
      LocalCluster cluster = new LocalCluster.Builder().withDaemonConf(daemon).build();
      return new LocalStack(zk, root, broker, amqpUrl, zkConnect, cluster);
    } catch (Exception e) {
      if (root != null) {
        root.close();
      }
      if (broker != null) {
        broker.close();
      }
      if (zk != null) {
        zk.close();
      }
      throw e;
    }
  }

  /** The broker URL (with its credentials: do not log it). */
  public String amqpUrl() {
    return amqpUrl;
  }

  public String zkConnect() {
    return zkConnect;
  }

  /**
   * Submits the stormslam topology under {@code name}; {@code extra} goes into its config.
   * Local mode checkpoints into the JVM's memory (the whole topology is this JVM) unless
   * {@code extra} says otherwise.
   */
  public void submit(String name, TopologySettings settings, Map<String, Object> extra)
      throws Exception {
    Config conf = SlamTopology.config(settings);
    conf.put(Checkpoints.KEY_STORE, "memory");
    conf.putAll(extra);
    cluster.submitTopology(name, conf, SlamTopology.build(settings));
  }

  /** The id Storm gave topology {@code name}, or null when none of that name runs. */
  public String topologyId(String name) throws Exception {
    return cluster.getTopologySummaries().stream().filter(s -> s.get_name().equals(name))
        .map(TopologySummary::get_id).findFirst().orElse(null);
  }

  /**
   * Kills topology {@code name} at once and waits (at most 30 s) until it is gone and its
   * worker has stopped: a spout still running would take the next gateway's scans. A kill that
   * fails (Nimbus lost its ZooKeeper session) is logged: closing the stack stops it anyway.
   * A topology whose worker has not started yet (a gateway that failed at once) is first given
   * up to 30 s to start: killed — or the stack closed — while the supervisor still localizes its
   * files, Storm's slot halts the whole JVM (exit status 20, "Unable to read local file").
   */
  public void kill(String name) {
    try {
      awaitWorker(name);
      KillOptions now = new KillOptions();
      now.set_wait_secs(0);
      cluster.killTopologyWithOpts(name, now);
      long deadline = System.nanoTime() + 30_000_000_000L;
      while (System.nanoTime() < deadline && (cluster.getTopologySummaries().stream()
          .anyMatch(s -> s.get_name().equals(name)) || usedWorkers() > 0)) {
        Utils.sleep(100);
      }
    } catch (Exception e) {
      LOG.warn("topology {} not killed ({}): the LocalCluster's shutdown stops it", name,
          e.toString());
    }
  }

  /**
   * Waits, at most 30 s, until an executor of topology {@code name} has sent a heartbeat (its
   * worker runs): before that Nimbus lists the assigned executors without their stats.
   */
  private void awaitWorker(String name) throws Exception {
    long deadline = System.nanoTime() + 30_000_000_000L;
    while (System.nanoTime() < deadline) {
      for (TopologySummary s : cluster.getTopologySummaries()) {
        if (s.get_name().equals(name) && cluster.getTopologyInfo(s.get_id()).get_executors()
            .stream().anyMatch(e -> e.is_set_stats())) {
          return;
        }
      }
      Utils.sleep(100);
    }
  }

  private int usedWorkers() throws Exception {
    return cluster.getClusterInfo().get_supervisors().stream()
        .mapToInt(s -> s.get_num_used_workers()).sum();
  }

  @Override
  public void close() {
    try {
      cluster.close();
    } catch (Exception e) {
      LOG.warn("LocalCluster did not close cleanly: {}", e.toString());
    }
    if (zkRoot != null) {
      zkRoot.close();
    }
    if (broker != null) {
      broker.close();
    }
    if (zkServer != null) {
      try {
        zkServer.close();
      } catch (Exception e) {
        LOG.warn("ZooKeeper did not close cleanly: {}", e.toString());
      }
    }
  }
}
