package org.stormslam.topology.local;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import com.rabbitmq.client.Channel;
import com.rabbitmq.client.Connection;
import com.rabbitmq.client.ConnectionFactory;
import java.nio.file.Path;
import java.time.Duration;
import java.util.Collections;
import java.util.List;
import java.util.Map;
import org.apache.curator.framework.CuratorFramework;
import org.apache.curator.framework.CuratorFrameworkFactory;
import org.apache.curator.retry.RetryNTimes;
import org.apache.storm.Config;
import org.junit.jupiter.api.AfterAll;
import org.junit.jupiter.params.ParameterizedTest;
import org.junit.jupiter.params.provider.ValueSource;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.config.SlamConfigLoader;
import org.stormslam.core.input.LogReaders;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.TestData;
import org.stormslam.topology.checkpoint.InMemoryCheckpointStore;
import org.stormslam.topology.idle.Doorbell;
import org.stormslam.topology.idle.DoorbellHook;
import org.stormslam.topology.settings.TopologySettings;
import org.stormslam.topology.spout.LaserScanSpout;
import org.stormslam.topology.testing.SerialReference;
import org.stormslam.topology.testing.TestConfigs;
import org.stormslam.topology.testing.WireGateway.Replies;
import org.stormslam.topology.testing.WireGateway;
import org.stormslam.topology.transport.AmqpParticleTransport;

/**
 * The invariant that proves the topology: for a lossless replay with the same seed and
 * configuration, the topology at p = 1 … 4 ScanMatcher tasks answers exactly what the serial
 * core computes — every processed reading's best pose, the final corrected trajectory and the
 * final map, bit for bit — on the ACES excerpt and the Simbad run, with several resamplings
 * (so particles and maps really move between tasks). Subclasses choose the broker.
 *
 * <p>Tuples are serialized even inside the one worker (Storm's testing option), so every
 * message really goes through our Kryo serializers.
 */
abstract class DistributedEqualsSerial {

  private static LocalStack stack;
  private static CuratorFramework zk;
  private static String brokerOfStack;

  /** The AMQP URL to test against, or null for the embedded broker. */
  abstract String brokerUrl();

  /** A short name for sessions and topologies. */
  abstract String brokerName();

  private LocalStack stack() throws Exception {
    if (stack == null || !String.valueOf(brokerUrl()).equals(brokerOfStack)) {
      closeStack();
      stack = LocalStack.start(brokerUrl(), null);
      brokerOfStack = String.valueOf(brokerUrl());
      zk = CuratorFrameworkFactory.newClient(stack.zkConnect(), 10_000, 5_000,
          new RetryNTimes(3, 200));
      zk.start();
    }
    return stack;
  }

  @AfterAll
  static void closeStack() {
    if (zk != null) {
      zk.close();
      zk = null;
    }
    if (stack != null) {
      stack.close();
      stack = null;
    }
  }

  static SlamConfig simbadConfig() {
    Path yaml = TestData.repoRoot().resolve("config/paper-simbad.yaml");
    return SlamConfigLoader.load(yaml).with(Parameter.particles, 20);
  }

  @ParameterizedTest(name = "ACES excerpt, p = {0}")
  @ValueSource(ints = {1, 2, 3, 4})
  void acesExcerptEqualsSerial(int p) throws Exception {
    List<LaserReading> readings = LogReaders.read(TestData.shipped("aces_300.clf"));
    check("aces", p, TestConfigs.acesExcerpt(), readings);
  }

  @ParameterizedTest(name = "Simbad 640 beams, p = {0}")
  @ValueSource(ints = {1, 2, 3, 4})
  void simbadEqualsSerial(int p) throws Exception {
    List<LaserReading> readings =
        LogReaders.read(TestData.sharedOrSkip("simbad/simbad_1.txt")).subList(0, 160);
    check("simbad", p, simbadConfig(), readings);
  }

  private void check(String data, int p, SlamConfig config, List<LaserReading> readings)
      throws Exception {
    SerialReference serial = SerialReference.run(config, readings);
    assertTrue(serial.resamplings() >= 3, "the run must resample several times, did "
        + serial.resamplings());
    String name = data + "-" + brokerName() + "-p" + p;
    TopologySettings settings = new TopologySettings(stack().amqpUrl(), stack.zkConnect(), null,
        p, config, Duration.ofSeconds(60));
    // a session ends 1 s after its gateway left (not the default 10 s: the test waits for it)
    stack.submit(name, settings, Map.of(Config.TOPOLOGY_TESTING_ALWAYS_TRY_SERIALIZE, true,
        LaserScanSpout.KEY_END_GRACE_MS, 1000));
    Replies replies;
    String session = name + "-" + System.nanoTime();
    try {
      replies = WireGateway.replay(stack.amqpUrl(), zk, session, readings, 2,
          Duration.ofSeconds(120));
      assertLeavesNothingBehind(session, p);
      // one worker: every bolt task is rung for each of its tuples, the spout for each scan
      assertEquals(Collections.nCopies(p + 6, DoorbellHook.LONGEST_RUNG),
          List.copyOf(Doorbell.hung(stack.topologyId(name)).values()),
          "the idle waits of the spout, the dispatcher, the p ScanMatchers and 4 other bolts");
    } finally {
      stack.kill(name);
    }
    serial.assertSameAs(replies);
  }

  /** Once its gateway is gone, a session's task queues and checkpoints are deleted. */
  private void assertLeavesNothingBehind(String session, int p) throws Exception {
    ConnectionFactory f = new ConnectionFactory();
    f.setUri(stack().amqpUrl());
    try (Connection c = f.newConnection()) {
      long deadline = System.nanoTime() + Duration.ofSeconds(20).toNanos();
      for (int t = 0; t < p; t++) {
        while (queueExists(c, AmqpParticleTransport.taskQueue(session, t))) {
          assertTrue(System.nanoTime() < deadline, "task queue " + t + " of " + session
              + " still there 20 s after the session ended");
          Thread.sleep(200);
        }
      }
    }
    assertEquals(0, InMemoryCheckpointStore.JVM.bytes(session), "checkpoints of " + session
        + " (deleted before the queues)");
  }

  private static boolean queueExists(Connection c, String queue) throws Exception {
    try (Channel ch = c.createChannel()) {
      ch.queueDeclarePassive(queue);
      return true;
    } catch (java.io.IOException e) {
      return false; // 404: the channel is closed by the broker
    }
  }
}
