package org.stormslam.topology.discovery;

import static org.junit.jupiter.api.Assertions.assertTrue;

import java.nio.charset.StandardCharsets;
import java.util.function.BooleanSupplier;
import org.apache.curator.framework.CuratorFramework;
import org.apache.curator.framework.CuratorFrameworkFactory;
import org.apache.curator.retry.ExponentialBackoffRetry;
import org.apache.curator.test.TestingServer;
import org.apache.zookeeper.CreateMode;
import org.junit.jupiter.api.Test;

/**
 * The spout's directory survives ZooKeeper restarts: after a restart and after its own session
 * expired it still knows the gateways registered, and finds those that register (again) after.
 */
class GatewayDirectoryRestartTest {

  private static String record(String session) {
    return "{\"session\": \"" + session + "\", \"scan_queue\": \"stormslam." + session
        + ".scans\", \"wire_version\": 2, \"rate\": \"lossless\"}";
  }

  private static void register(CuratorFramework gateway, String session) throws Exception {
    gateway.create().creatingParentsIfNeeded().withMode(CreateMode.EPHEMERAL)
        .forPath(GatewayDirectory.PATH + "/" + session,
            record(session).getBytes(StandardCharsets.UTF_8));
  }

  private static void within10s(BooleanSupplier condition, String what) throws Exception {
    long end = System.nanoTime() + 10_000_000_000L;
    while (!condition.getAsBoolean() && System.nanoTime() < end) {
      Thread.sleep(50);
    }
    assertTrue(condition.getAsBoolean(), what);
  }

  private static CuratorFramework client(TestingServer zk) {
    CuratorFramework c = CuratorFrameworkFactory.newClient(zk.getConnectString(), 5000, 5000,
        new ExponentialBackoffRetry(250, 5));
    c.start();
    return c;
  }

  @Test
  void findsTheGatewaysAgainAfterARestartAndAfterItsSessionExpired() throws Exception {
    try (TestingServer zk = new TestingServer(true);
        CuratorFramework spout = client(zk);
        CuratorFramework gateway = client(zk);
        GatewayDirectory d = GatewayDirectory.watch(spout)) {
      register(gateway, "before");
      within10s(() -> d.contains("before"), "registered before the restart");

      zk.restart(); // the same data: sessions and ephemeral znodes survive
      register(gateway, "after-restart");
      within10s(() -> d.contains("before") && d.contains("after-restart"),
          "both after the restart: " + d.gateways());

      // the spout's own session expires: Curator opens a new one, the cache reads again
      spout.getZookeeperClient().getZooKeeper().getTestable().injectSessionExpiration();
      register(gateway, "after-expiry");
      within10s(() -> d.contains("before") && d.contains("after-restart")
          && d.contains("after-expiry"), "all three after the expiry: " + d.gateways());
    }
  }
}
