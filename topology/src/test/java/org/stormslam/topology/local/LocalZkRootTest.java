package org.stormslam.topology.local;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertNotNull;
import static org.junit.jupiter.api.Assertions.assertNull;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.time.Duration;
import java.util.List;
import java.util.Map;
import org.apache.curator.framework.CuratorFramework;
import org.apache.curator.framework.CuratorFrameworkFactory;
import org.apache.curator.retry.RetryOneTime;
import org.apache.curator.test.TestingServer;
import org.apache.zookeeper.CreateMode;
import org.junit.jupiter.api.AfterEach;
import org.junit.jupiter.api.BeforeEach;
import org.junit.jupiter.api.Test;
import org.stormslam.topology.settings.TopologySettings;
import org.stormslam.topology.testing.TestConfigs;

/**
 * A local run against an external ZooKeeper leaves nothing of Storm's in it — even when the run
 * failed — and copes with what a crashed run left: runs never share Storm's znodes.
 */
class LocalZkRootTest {

  private TestingServer external;
  private CuratorFramework zk;

  @BeforeEach
  void startZooKeeper() throws Exception {
    external = new TestingServer(true);
    zk = CuratorFrameworkFactory.newClient(external.getConnectString(), new RetryOneTime(100));
    zk.start();
  }

  @AfterEach
  void stopZooKeeper() throws Exception {
    zk.close();
    external.close();
  }

  @Test
  void aFailedRunLeavesNoZnodesOfStormInTheExternalZooKeeper() throws Exception {
    try (LocalStack stack = LocalStack.start(null, external.getConnectString())) {
      List<String> roots = LocalZkRoot.roots(zk);
      assertEquals(1, roots.size(), "the run's own root");
      assertNull(zk.checkExists().forPath("/storm"), "nothing in Storm's default root");
      assertNotNull(zk.checkExists().forPath(LocalZkRoot.PARENT + "/" + roots.get(0)
          + "/leader-lock"), "Nimbus keeps its leader lock under the run's root");
      TopologySettings settings = new TopologySettings(stack.amqpUrl(), stack.zkConnect(),
          "failing", 1, TestConfigs.acesExcerpt(), Duration.ofSeconds(5));
      // Storm refuses the name: the run fails after its Nimbus took the leadership
      assertThrows(Exception.class, () -> stack.submit("no/slashes", settings, Map.of()));
    }
    assertEquals(List.of(), LocalZkRoot.roots(zk));
    assertNull(zk.checkExists().forPath("/storm"));
  }

  @Test
  void aLaterRunDeletesWhatACrashedRunLeftAndKeepsALiveRunsRoot() throws Exception {
    String dead = LocalZkRoot.PARENT + "/run-1-1";
    zk.create().creatingParentsIfNeeded().forPath(dead + "/storms/stormslam-x-1-1");
    zk.create().creatingParentsIfNeeded().forPath(dead + "/assignments/stormslam-x-1-1");
    String live = LocalZkRoot.PARENT + "/run-2-2";
    try (CuratorFramework other = CuratorFrameworkFactory.newClient(
        external.getConnectString(), new RetryOneTime(100))) {
      other.start();
      other.create().creatingParentsIfNeeded().forPath(live + "/storms");
      other.create().withMode(CreateMode.EPHEMERAL).forPath(live + "/" + LocalZkRoot.OWNER);
      try (LocalStack stack = LocalStack.start(null, external.getConnectString())) {
        assertNull(zk.checkExists().forPath(dead), "the crashed run's root was deleted");
        assertNotNull(zk.checkExists().forPath(live), "a running run's root is kept");
        assertEquals(2, LocalZkRoot.roots(zk).size());
      }
      assertEquals(List.of("run-2-2"), LocalZkRoot.roots(zk));
    }
    // its owner's session ended: the next sweep deletes it
    assertEquals(1, LocalZkRoot.sweep(zk));
    assertTrue(LocalZkRoot.roots(zk).isEmpty());
  }
}
