package org.stormslam.topology.discovery;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.nio.charset.StandardCharsets;
import java.util.List;
import java.util.function.BooleanSupplier;
import org.apache.curator.framework.CuratorFramework;
import org.apache.curator.framework.CuratorFrameworkFactory;
import org.apache.curator.retry.RetryNTimes;
import org.apache.curator.test.TestingServer;
import org.apache.zookeeper.CreateMode;
import org.junit.jupiter.api.AfterAll;
import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.Test;
import org.stormslam.topology.discovery.GatewayDirectory.Gateway;

/** The gateways' znodes as the spout sees them (docs/gateway-protocol.md, "Discovery"). */
class GatewayDirectoryTest {

  private static TestingServer zk;
  private static CuratorFramework client;

  @BeforeAll
  static void start() throws Exception {
    zk = new TestingServer(true);
    client = CuratorFrameworkFactory.newClient(zk.getConnectString(), new RetryNTimes(3, 100));
    client.start();
  }

  @AfterAll
  static void stop() throws Exception {
    client.close();
    zk.close();
  }

  private static String record(String session, int version, String rate) {
    return "{\"session\": \"" + session + "\", \"broker_url\": \"amqp://127.0.0.1:5672/%2F\","
        + " \"scan_queue\": \"stormslam." + session + ".scans\", \"reply_queue\": \"stormslam."
        + session + ".replies\", \"wire_version\": " + version + ", \"rate\": \"" + rate + "\"}";
  }

  private static void register(String znode, String data) throws Exception {
    client.create().creatingParentsIfNeeded().withMode(CreateMode.EPHEMERAL)
        .forPath(GatewayDirectory.PATH + "/" + znode, data.getBytes(StandardCharsets.UTF_8));
  }

  private static void await(BooleanSupplier condition, String what) throws InterruptedException {
    for (int k = 0; k < 100 && !condition.getAsBoolean(); k++) {
      Thread.sleep(50);
    }
    assertTrue(condition.getAsBoolean(), what);
  }

  @Test
  void findsValidGatewaysOldestFirstAndIgnoresBadRecords() throws Exception {
    try (GatewayDirectory d = GatewayDirectory.watch(client)) {
      register("first", record("first", 2, "lossless"));
      Thread.sleep(20); // distinct creation times
      register("second", record("second", 2, "realtime"));
      register("future", record("future", 3, "lossless"));
      register("old", record("old", 1, "lossless"));
      register("garbled", "{not json");
      register("liar", record("someone-else", 2, "lossless"));
      register("odd-rate", record("odd-rate", 2, "warp"));
      register("huge", record("huge", 2, "lossless").replace("}",
          ", \"padding\": \"" + "x".repeat(GatewayDirectory.MAX_RECORD_BYTES) + "\"}"));
      register("12", record("12", 2, "lossless").replace("\"12\",", "12,"));
      register("text-version", record("text-version", 2, "lossless").replace(": 2,", ": \"2\","));
      register("multi-line", record("multi-line", 2, "lossless").replace("multi-line\"",
          "multi-line\\nWARN forged line\""));
      await(() -> d.gateways().size() == 2 && d.ignored() == 9, "2 gateways, 9 ignored: "
          + d.gateways() + ", " + d.ignored());
      List<Gateway> gateways = d.gateways();
      assertEquals(List.of("first", "second"), gateways.stream().map(Gateway::session).toList());
      assertEquals("stormslam.second.scans", gateways.get(1).scanQueue());
      assertEquals("realtime", gateways.get(1).rate());

      client.delete().forPath(GatewayDirectory.PATH + "/first");
      await(() -> !d.contains("first"), "a gateway whose znode is gone is gone");
      assertFalse(d.contains("future"));
      assertEquals(List.of("second"), d.gateways().stream().map(Gateway::session).toList());
    }
  }

  @Test
  void aRecordIsQuotedInItsWarningOnOneLineAndShort() {
    assertEquals("session must be 1-64 characters of [A-Za-z0-9_-]: multi-line?WARN forged",
        GatewayDirectory.quoted(
            "session must be 1-64 characters of [A-Za-z0-9_-]: multi-line\nWARN forged"));
    assertEquals("x".repeat(200) + "...", GatewayDirectory.quoted("x".repeat(5000)));
  }
}
