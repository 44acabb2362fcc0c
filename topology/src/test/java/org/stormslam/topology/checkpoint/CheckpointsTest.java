package org.stormslam.topology.checkpoint;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import com.esotericsoftware.kryo.Kryo;
import java.time.Duration;
import java.util.List;
import java.util.Map;
import org.junit.jupiter.api.AfterEach;
import org.junit.jupiter.api.Test;
import org.stormslam.core.input.LogReaders;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.TestData;
import org.stormslam.topology.kryo.SlamKryo;
import org.stormslam.topology.messages.ParticleValuesMessage;
import org.stormslam.topology.messages.TaskCheckpoint;
import org.stormslam.topology.testing.LocalRedis;

/**
 * A checkpoint is complete only when every part is written: the dispatcher does not mark one
 * whose part a task or the resampler could not write, and the last complete one stays.
 */
class CheckpointsTest {

  private static final String SESSION = "checkpoints-test-" + ProcessHandle.current().pid();
  private final Kryo kryo = SlamKryo.create();
  private final Checkpoints checkpoints = Checkpoints.of(InMemoryCheckpointStore.JVM, 5);

  @AfterEach
  void removeSession() {
    InMemoryCheckpointStore.JVM.deleteSession(SESSION);
  }

  private void writeTask(long step, int task) {
    checkpoints.store().put(SESSION, Checkpoints.taskKey(step, task), SlamKryo.encode(kryo,
        new TaskCheckpoint(new ParticleValuesMessage(SESSION, step, task, List.of()), List.of())));
  }

  private void writeResampler(long step) {
    checkpoints.store().put(SESSION, Checkpoints.resamplerKey(step), new byte[] {1, 2, 3});
  }

  private void writeDispatcher(long step) {
    checkpoints.store().put(SESSION, Checkpoints.dispatcherKey(step), new byte[] {4, 5});
  }

  @Test
  void aCheckpointWithAMissingTaskPartIsNotComplete() {
    writeTask(4, 0);
    writeResampler(4);
    writeDispatcher(4);
    CheckpointException e = assertThrows(CheckpointException.class,
        () -> checkpoints.complete(SESSION, 4, new int[] {0, 1}));
    assertTrue(e.getMessage().contains("task.4.1"), e.getMessage());
    assertEquals(Checkpoints.START, checkpoints.lastComplete(SESSION));
  }

  @Test
  void aCheckpointWithoutTheResamplersPartIsNotComplete() {
    writeTask(4, 0);
    writeTask(4, 1);
    writeDispatcher(4);
    assertThrows(CheckpointException.class,
        () -> checkpoints.complete(SESSION, 4, new int[] {0, 1}));
    assertEquals(Checkpoints.START, checkpoints.lastComplete(SESSION));
  }

  @Test
  void aCheckpointWithoutTheDispatchersPartIsNotComplete() {
    writeTask(4, 0);
    writeTask(4, 1);
    writeResampler(4);
    assertThrows(CheckpointException.class,
        () -> checkpoints.complete(SESSION, 4, new int[] {0, 1}));
    assertEquals(Checkpoints.START, checkpoints.lastComplete(SESSION));
  }

  @Test
  void anIncompleteCheckpointLeavesTheLastCompleteOneAsItWas() {
    writeTask(4, 0);
    writeTask(4, 1);
    writeResampler(4);
    writeDispatcher(4);
    assertTrue(checkpoints.complete(SESSION, 4, new int[] {0, 1}) > 0);
    assertEquals(4, checkpoints.lastComplete(SESSION));
    writeTask(9, 0);
    writeResampler(9);
    writeDispatcher(9);
    assertThrows(CheckpointException.class,
        () -> checkpoints.complete(SESSION, 9, new int[] {0, 1}));
    assertEquals(4, checkpoints.lastComplete(SESSION));
    assertTrue(checkpoints.store().has(SESSION, Checkpoints.taskKey(4, 1)),
        "checkpoint 4's parts are kept");
  }

  @Test
  void theStatusOfASessionIsItsLastCheckpointWithItsTasksAndTheLoggedScans() throws Exception {
    writeTask(4, 0);
    writeTask(4, 2);
    writeResampler(4);
    writeDispatcher(4);
    checkpoints.complete(SESSION, 4, new int[] {0, 2});
    LaserReading first = LogReaders.read(TestData.shipped("aces_300.clf")).get(0);
    checkpoints.log(SESSION, new Checkpoints.TakenScan(0, 0, true, first));
    LaserReading back = checkpoints.scansFrom(SESSION, 0).get(0).reading();
    assertEquals(List.of(first.stamp(), first.odometry(), first.laser()),
        List.of(back.stamp(), back.odometry(), back.laser()));
    assertArrayEquals(first.ranges(), back.ranges());
    Checkpoints.Status status = checkpoints.status(SESSION);
    assertEquals(4, status.lastComplete());
    assertEquals(List.of(0, 2), status.liveTasks());
    assertEquals(1, status.scansLogged());
    assertEquals(checkpoints.store().bytes(SESSION), status.bytes());
    assertTrue(checkpoints.hasSession(SESSION), "the session has begun: scan 0 is logged");
  }

  @Test
  void aCompleteCheckpointNeedsOnlyTheLiveTasksParts() {
    // task 2 was lost before step 9: the live tasks 0 and 1 hold every particle
    writeTask(9, 0);
    writeTask(9, 1);
    writeResampler(9);
    writeDispatcher(9);
    checkpoints.complete(SESSION, 9, new int[] {0, 1});
    assertEquals(9, checkpoints.lastComplete(SESSION));
  }

  @Test
  void aStoreThatFailsIsLoggedCountedByTheCallerAndLeavesNothingComplete() throws Exception {
    Checkpoints dead = Checkpoints.of(RedisCheckpointStore.of(
        "redis://127.0.0.1:" + LocalRedis.deadPort() + "/0", Duration.ofSeconds(1)), 5);
    assertFalse(dead.attempt("task 0", SESSION,
        () -> dead.store().put(SESSION, Checkpoints.taskKey(4, 0), new byte[1])));
    assertFalse(dead.attempt("dispatcher", SESSION,
        () -> dead.complete(SESSION, 4, new int[] {0})));
    assertTrue(checkpoints.attempt("task 0", SESSION, () -> writeTask(4, 0)));
  }

  @Test
  void theStoreIsChosenByTheTopologyConfiguration() {
    assertEquals(null, Checkpoints.fromStormConf(Map.of(Checkpoints.KEY_STORE, "none")));
    assertEquals(InMemoryCheckpointStore.JVM, Checkpoints.fromStormConf(
        Map.of(Checkpoints.KEY_STORE, "memory")).store());
    assertTrue(Checkpoints.fromStormConf(Map.of(Checkpoints.KEY_STORE, "redis",
        Checkpoints.KEY_REDIS_URL, "redis://127.0.0.1:1/0")).store()
        instanceof RedisCheckpointStore);
    IllegalArgumentException e = assertThrows(IllegalArgumentException.class,
        () -> Checkpoints.fromStormConf(Map.of(Checkpoints.KEY_STORE, "disk")));
    assertTrue(e.getMessage().contains("memory, redis or none"), e.getMessage());
  }
}
