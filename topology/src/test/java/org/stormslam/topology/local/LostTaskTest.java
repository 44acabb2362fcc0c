package org.stormslam.topology.local;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.time.Duration;
import java.util.List;
import java.util.Map;
import org.apache.curator.framework.CuratorFramework;
import org.apache.curator.framework.CuratorFrameworkFactory;
import org.apache.curator.retry.RetryNTimes;
import org.apache.storm.Config;
import org.junit.jupiter.api.AfterAll;
import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.params.ParameterizedTest;
import org.junit.jupiter.params.provider.ValueSource;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.input.LogReaders;
import org.stormslam.core.map.OccupancyMap;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.TestData;
import org.stormslam.core.wire.PoseReply;
import org.stormslam.topology.bolts.RestartFault;
import org.stormslam.topology.bolts.ScanMatcherBolt;
import org.stormslam.topology.checkpoint.Checkpoints;
import org.stormslam.topology.settings.TopologySettings;
import org.stormslam.topology.testing.LocalRedis;
import org.stormslam.topology.testing.SerialReference;
import org.stormslam.topology.testing.TestConfigs;
import org.stormslam.topology.testing.WireGateway.Replies;
import org.stormslam.topology.testing.WireGateway;
import org.stormslam.topology.transport.ParticleTransports;

/**
 * Still mapping when a worker dies: one of three ScanMatcher tasks stops answering in the
 * middle of the run. With checkpoints (local mode's default) the run goes back to the last one,
 * the two live tasks share the particles and redo the steps since, and the run ends exactly as
 * the serial core's. Without, the silent task's particles are dropped, the survivors resampled
 * back to N over the two live tasks, and every later step completes with them — no scan
 * unanswered, no step abandoned, and the trajectory stays near the serial core's. The
 * recovery is run on both stores: the JVM's and Redis (a cluster's).
 */
class LostTaskTest {

  private static final int SILENT_FROM_STEP = 8;
  private static LocalStack stack;
  private static CuratorFramework zk;
  private static final List<LaserReading> READINGS = readings();
  private static final SlamConfig CONFIG = TestConfigs.acesExcerpt();

  private static List<LaserReading> readings() {
    try {
      return LogReaders.read(TestData.shipped("aces_300.clf"));
    } catch (java.io.IOException e) {
      throw new java.io.UncheckedIOException(e);
    }
  }

  @BeforeAll
  static void startStack() throws Exception {
    stack = LocalStack.start(null, null);
    zk = CuratorFrameworkFactory.newClient(stack.zkConnect(), new RetryNTimes(3, 200));
    zk.start();
  }

  @AfterAll
  static void stopStack() {
    zk.close();
    stack.close();
  }

  private static Replies runWithSilentTask(String name, Map<String, Object> checkpoints)
      throws Exception {
    Map<String, Object> conf = new java.util.HashMap<>(checkpoints);
    conf.put(ScanMatcherBolt.SILENT_TASK, "1:" + SILENT_FROM_STEP);
    return run(name, conf);
  }

  private static Replies run(String name, Map<String, Object> extra) throws Exception {
    Map<String, Object> conf = new java.util.HashMap<>(extra);
    conf.put(Config.TOPOLOGY_TESTING_ALWAYS_TRY_SERIALIZE, true);
    stack.submit(name, new TopologySettings(stack.amqpUrl(), stack.zkConnect(), null, 3, CONFIG,
        Duration.ofSeconds(2)), conf);
    try {
      return WireGateway.replay(stack.amqpUrl(), zk, name + "-" + System.nanoTime(), READINGS,
          2, Duration.ofSeconds(120));
    } finally {
      stack.kill(name);
    }
  }

  @Test
  void withCheckpointsTheRunEndsAsIfNothingHadHappened() throws Exception {
    Replies replies = runWithSilentTask("recovered-task",
        Map.of(Checkpoints.KEY_STORE, "memory", Checkpoints.KEY_INTERVAL, 5));
    SerialReference.run(CONFIG, READINGS).assertSameAs(replies);
    for (PoseReply r : replies.poses().values()) {
      if (!r.timings().isEmpty() && r.step() > SILENT_FROM_STEP) {
        assertEquals(2, SerialReference.timing(r, "live_tasks"), "live tasks at " + r.step());
      }
    }
  }

  /**
   * A worker JVM killed and restarted takes the state of its participants with it: the one
   * holding a ScanMatcher task, or the one holding the dispatcher, the resampler, the map builder
   * and a task. (In one JVM the bolts forget their state, as restarted ones start without it.)
   */
  @ParameterizedTest(name = "{0}")
  @ValueSource(strings = {"scanmatcher-1:12",
      "dispatcher:17,resampler:17,mapbuilder:17,scanmatcher-0:17"})
  void aRestartedWorkerCostsARewindNotTheResult(String restarts) throws Exception {
    Replies replies = run("restarted-" + restarts.length(), Map.of(Checkpoints.KEY_STORE,
        "memory", Checkpoints.KEY_INTERVAL, 5, RestartFault.KEY, restarts));
    SerialReference.run(CONFIG, READINGS).assertSameAs(replies);
    PoseReply last = replies.poses().get(READINGS.size() - 1L);
    long liveAtEnd = replies.poses().values().stream()
        .filter(r -> !r.timings().isEmpty() && r.step() > 30)
        .mapToLong(r -> (long) SerialReference.timing(r, "live_tasks")).min().orElse(0);
    assertEquals(3, liveAtEnd, "all three tasks take part again (last step " + last.step() + ")");
  }

  @Test
  void withCheckpointsInRedisTheRunEndsAsIfNothingHadHappened() throws Exception {
    // the store of a cluster: the tasks' parts, the patches and the resampler's tree go
    // through a real redis-server and come back for the rewind
    String url = LocalRedis.url();
    Replies replies;
    try {
      replies = runWithSilentTask("recovered-task-redis", Map.of(Checkpoints.KEY_STORE,
          "redis", Checkpoints.KEY_REDIS_URL, url, Checkpoints.KEY_INTERVAL, 5));
    } finally {
      // the topology may be killed before the session's end reaches the resampler
      LocalRedis.deleteSessions("recovered-task-redis-");
    }
    SerialReference.run(CONFIG, READINGS).assertSameAs(replies);
    assertTrue(replies.poses().values().stream()
        .anyMatch(r -> r.timings().stream().anyMatch(t -> t.name().equals("checkpoint_bytes"))),
        "checkpoints completed in Redis");
  }

  @Test
  void aGatewayBackWithinTheSessionGraceGoesOnWithTheSameSession() throws Exception {
    // as `replay --resume`: the gateway goes away once scan 120 is answered (its znode gone,
    // its queues left) and a new one goes on 3 s later, within the spout's end grace (10 s)
    String name = "resumed-gateway";
    stack.submit(name, new TopologySettings(stack.amqpUrl(), stack.zkConnect(), null, 3, CONFIG,
        Duration.ofSeconds(2)), Map.of(Config.TOPOLOGY_TESTING_ALWAYS_TRY_SERIALIZE, true,
        Checkpoints.KEY_STORE, "memory", Checkpoints.KEY_INTERVAL, 5));
    try {
      String session = name + "-" + System.nanoTime();
      WireGateway.Progress progress = new WireGateway.Progress();
      WireGateway.replay(stack.amqpUrl(), zk, session, READINGS, "lossless", 2, Map.of(),
          Duration.ofSeconds(120), progress, 120);
      Thread.sleep(3000); // away, not a measurement
      Replies replies = WireGateway.replay(stack.amqpUrl(), zk, session, READINGS, "lossless",
          2, Map.of(), Duration.ofSeconds(120), progress, -1);
      SerialReference.run(CONFIG, READINGS).assertSameAs(replies);
    } finally {
      stack.kill(name);
    }
  }

  @Test
  void lostReassignmentMessagesCostARewindNotTheResult() throws Exception {
    // the AMQP transport of every participant loses some of the messages it sends
    Replies replies = run("lost-messages", Map.of(Checkpoints.KEY_STORE, "memory",
        Checkpoints.KEY_INTERVAL, 5, ParticleTransports.KEY_FAULTS, "seed=5,drop=0.05"));
    SerialReference.run(CONFIG, READINGS).assertSameAs(replies);
  }

  @Test
  void withoutCheckpointsTheRunGoesOnWithTheLiveTasks() throws Exception {
    Replies replies = runWithSilentTask("lost-task",
        Map.of(Checkpoints.KEY_STORE, "none"));
    List<LaserReading> readings = READINGS;
    SlamConfig config = CONFIG;
    assertEquals(readings.size(), replies.poses().size(), "every scan answered");
    int afterLoss = 0;
    for (PoseReply r : replies.poses().values()) {
      if (r.timings().isEmpty()) {
        continue; // gated
      }
      assertTrue(r.timings().stream().noneMatch(t -> t.name().equals("abandoned")),
          "step " + r.step() + " abandoned");
      double live = SerialReference.timing(r, "live_tasks");
      assertEquals(r.step() < SILENT_FROM_STEP ? 3 : 2, live, "live tasks at step " + r.step());
      if (r.step() > SILENT_FROM_STEP) {
        afterLoss++;
      }
    }
    assertTrue(afterLoss > 20, "steps mapped after the loss: " + afterLoss);
    SerialReference serial = SerialReference.run(config, readings);
    Pose2D end = replies.trajectory().pose(replies.trajectory().size() - 1);
    Pose2D serialEnd = serial.trajectory().get(serial.trajectory().size() - 1).pose();
    assertTrue(Math.hypot(end.x() - serialEnd.x(), end.y() - serialEnd.y()) < 0.5,
        "end pose " + end + " vs the serial core's " + serialEnd);
    OccupancyMap map = replies.map().map();
    long occupied = 0;
    for (byte c : map.cells()) {
      occupied += c == OccupancyMap.OCCUPIED ? 1 : 0;
    }
    assertTrue(occupied > 1000, "a map of walls: " + occupied + " occupied cells");
  }
}
