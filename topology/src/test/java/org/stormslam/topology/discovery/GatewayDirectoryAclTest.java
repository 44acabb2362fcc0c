package org.stormslam.topology.discovery;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.nio.charset.StandardCharsets;
import java.util.List;
import java.util.Map;
import java.util.Optional;
import java.util.function.BooleanSupplier;
import org.apache.curator.framework.CuratorFramework;
import org.apache.curator.retry.RetryNTimes;
import org.apache.curator.test.TestingServer;
import org.apache.zookeeper.CreateMode;
import org.apache.zookeeper.KeeperException;
import org.apache.zookeeper.ZooDefs;
import org.junit.jupiter.api.Test;
import org.stormslam.topology.discovery.GatewayDirectory.Gateway;

/**
 * The directory with the registry's digest credentials (docs/gateway-protocol.md, "Discovery")
 * against a real ZooKeeper server of the test's own: it serves the gateways that registered
 * with the credentials, and ignores and counts a record made without them.
 */
class GatewayDirectoryAclTest {

  private static final ZkDigest DIGEST = ZkDigest.from(Map.of(ZkDigest.ENV,
      "stormslam:t3st-only-s3cret")::get).orElseThrow(); // test fixture: a throwaway password

  private static String record(String session) {
    return "{\"session\": \"" + session + "\", \"scan_queue\": \"stormslam." + session
        + ".scans\", \"wire_version\": 2, \"rate\": \"lossless\"}";
  }

  private static CuratorFramework started(TestingServer zk, Optional<ZkDigest> digest) {
    CuratorFramework c = GatewayDirectory.client(zk.getConnectString(), 5000,
        new RetryNTimes(3, 100), digest);
    c.start();
    return c;
  }

  private static void register(CuratorFramework gateway, String session, boolean withAcl)
      throws Exception {
    var create = gateway.create().creatingParentsIfNeeded().withMode(CreateMode.EPHEMERAL);
    (withAcl ? create.withACL(DIGEST.acl(), true) : create)
        .forPath(GatewayDirectory.PATH + "/" + session,
            record(session).getBytes(StandardCharsets.UTF_8));
  }

  private static void await(BooleanSupplier condition, String what) throws InterruptedException {
    for (int k = 0; k < 200 && !condition.getAsBoolean(); k++) {
      Thread.sleep(50);
    }
    assertTrue(condition.getAsBoolean(), what);
  }

  private static List<String> sessions(GatewayDirectory d) {
    return d.gateways().stream().map(Gateway::session).toList();
  }

  @Test
  void withTheCredentialsItServesAuthenticatedRecordsOnly() throws Exception {
    try (TestingServer zk = new TestingServer(true);
        CuratorFramework open = started(zk, Optional.empty());
        CuratorFramework gateway = started(zk, Optional.of(DIGEST));
        CuratorFramework spout = started(zk, Optional.of(DIGEST));
        CuratorFramework unauthenticatedSpout = started(zk, Optional.empty())) {
      // an earlier run without credentials: an open parent and a record anyone could have made
      register(open, "made-without", false);
      // a gateway with the credentials protects the parents (as the gateway's registry does)
      gateway.setACL().withACL(DIGEST.acl()).forPath("/stormslam");
      gateway.setACL().withACL(DIGEST.acl()).forPath(GatewayDirectory.PATH);
      register(gateway, "authenticated", true);
      assertThrows(KeeperException.NoAuthException.class, () -> register(open, "intruder", false));
      assertThrows(KeeperException.NoAuthException.class,
          () -> open.delete().forPath(GatewayDirectory.PATH + "/authenticated"));

      try (GatewayDirectory d = GatewayDirectory.watch(spout, Optional.of(DIGEST));
          GatewayDirectory anyone = GatewayDirectory.watch(unauthenticatedSpout)) {
        await(() -> d.contains("authenticated") && d.ignored() == 1,
            "the authenticated gateway, the other ignored: " + d.gateways() + ", " + d.ignored());
        assertEquals(List.of("authenticated"), sessions(d));
        // without credentials the directory reads both records, as before the ACL
        await(() -> anyone.gateways().size() == 2, "both: " + anyone.gateways());
        assertEquals(0, anyone.ignored());

        // a record made with the credentials and changed to nonsense is ignored too
        gateway.setData().forPath(GatewayDirectory.PATH + "/authenticated",
            "{not json".getBytes(StandardCharsets.UTF_8));
        await(() -> !d.contains("authenticated") && d.ignored() == 2, "ignored: " + d.ignored());
      }
      assertEquals(ZooDefs.Perms.READ, open.getACL().forPath(GatewayDirectory.PATH).stream()
          .filter(a -> a.getId().equals(ZooDefs.Ids.ANYONE_ID_UNSAFE)).findFirst().orElseThrow()
          .getPerms());
    }
  }
}
