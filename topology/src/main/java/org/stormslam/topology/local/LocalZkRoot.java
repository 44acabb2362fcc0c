package org.stormslam.topology.local;

import java.util.List;
import org.apache.curator.framework.CuratorFramework;
import org.apache.curator.framework.CuratorFrameworkFactory;
import org.apache.curator.framework.state.ConnectionState;
import org.apache.curator.retry.ExponentialBackoffRetry;
import org.apache.curator.utils.ZKPaths;
import org.apache.zookeeper.CreateMode;
import org.apache.zookeeper.KeeperException;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;

/**
 * The ZooKeeper root of one local run's Storm ({@code storm.zookeeper.root}) in an external
 * ZooKeeper: {@code /stormslam-local/run-<pid>-<ms>}, so that runs never share Storm's znodes
 * (a crashed run's topology, assignments or Nimbus leader lock would otherwise make every later
 * run fail with "Nimbus failed to gain leadership"). The root holds an ephemeral {@code owner}
 * znode, created with it in one transaction and again after a ZooKeeper session expiry: a
 * root without one belongs to a run that died, and the next run deletes it. {@link #close}
 * deletes the run's root, also after a failure.
 */
final class LocalZkRoot implements AutoCloseable {

  private static final Logger LOG = LoggerFactory.getLogger(LocalZkRoot.class);

  static final String PARENT = "/stormslam-local";
  static final String OWNER = "owner";
  private static final int TIMEOUT_MS = 10_000;

  private final CuratorFramework zk;
  private final String root;

  private LocalZkRoot(CuratorFramework zk, String root) {
    this.zk = zk;
    this.root = root;
  }

  /** Deletes the roots of dead runs and makes this run's; an exception when ZooKeeper is away. */
  static LocalZkRoot create(String zkConnect) throws Exception {
    CuratorFramework zk = CuratorFrameworkFactory.newClient(zkConnect, TIMEOUT_MS, TIMEOUT_MS,
        new ExponentialBackoffRetry(250, 3));
    zk.start();
    try {
      if (!zk.blockUntilConnected(TIMEOUT_MS, java.util.concurrent.TimeUnit.MILLISECONDS)) {
        throw new IllegalStateException("cannot reach ZooKeeper at " + zkConnect + " within "
            + TIMEOUT_MS / 1000 + " s");
      }
      sweep(zk);
      String root = ZKPaths.makePath(PARENT,
          "run-" + ProcessHandle.current().pid() + "-" + System.currentTimeMillis());
      zk.createContainers(PARENT);
      zk.transaction().forOperations(
          zk.transactionOp().create().forPath(root),
          zk.transactionOp().create().withMode(CreateMode.EPHEMERAL)
              .forPath(ZKPaths.makePath(root, OWNER)));
      LocalZkRoot r = new LocalZkRoot(zk, root);
      zk.getConnectionStateListenable().addListener((client, state) -> {
        if (state == ConnectionState.RECONNECTED) {
          r.claimAgain();
        }
      });
      return r;
    } catch (Exception e) {
      zk.close();
      throw e;
    }
  }

  /** Storm's root for this run. */
  String path() {
    return root;
  }

  /** After a session expiry the owner znode is gone: claim the root again. */
  private void claimAgain() {
    try {
      zk.create().withMode(CreateMode.EPHEMERAL).forPath(ZKPaths.makePath(root, OWNER));
      LOG.info("ZooKeeper session renewed: {} claimed again", root);
    } catch (KeeperException.NodeExistsException alive) {
      // the session survived the disconnection
    } catch (Exception e) {
      LOG.warn("cannot claim {} again: {}", root, e.toString());
    }
  }

  /** Deletes the roots whose run is gone (no owner), each with everything under it. */
  static int sweep(CuratorFramework zk) throws Exception {
    if (zk.checkExists().forPath(PARENT) == null) {
      return 0;
    }
    int deleted = 0;
    for (String run : zk.getChildren().forPath(PARENT)) {
      String path = ZKPaths.makePath(PARENT, run);
      if (zk.checkExists().forPath(ZKPaths.makePath(path, OWNER)) == null) {
        try {
          zk.delete().deletingChildrenIfNeeded().forPath(path);
          deleted++;
          LOG.info("deleted {}, left in ZooKeeper by a local run that did not end", path);
        } catch (KeeperException.NoNodeException raced) {
          // another run swept it first
        }
      }
    }
    return deleted;
  }

  /** The runs' roots now in ZooKeeper (for tests and checks). */
  static List<String> roots(CuratorFramework zk) throws Exception {
    return zk.checkExists().forPath(PARENT) == null ? List.of()
        : zk.getChildren().forPath(PARENT);
  }

  @Override
  public void close() {
    try {
      zk.delete().deletingChildrenIfNeeded().forPath(root);
    } catch (KeeperException.NoNodeException gone) {
      // nothing left
    } catch (Exception e) {
      LOG.warn("cannot delete {} from ZooKeeper ({}): the next local run will", root,
          e.toString());
    } finally {
      zk.close();
    }
  }
}
