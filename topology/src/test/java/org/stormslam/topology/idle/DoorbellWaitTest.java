package org.stormslam.topology.idle;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTimeoutPreemptively;

import java.time.Duration;
import java.util.Map;
import java.util.concurrent.Callable;
import java.util.concurrent.FutureTask;
import java.util.concurrent.TimeUnit;
import java.util.concurrent.atomic.AtomicReference;
import org.apache.storm.Config;
import org.apache.storm.policy.IWaitStrategy.WaitSituation;
import org.junit.jupiter.api.AfterEach;
import org.junit.jupiter.api.Test;

/**
 * An idle bolt's wait: on its doorbell when it has one, Storm's progressive wait when not. Each
 * scenario runs on a thread of its own (a bell belongs to the thread that hangs it); hour-long
 * bells make a lost ring a hang, which the timeouts turn into a failure.
 */
class DoorbellWaitTest {

  private static final String TOPOLOGY = "doorbell-test";
  private static final long HOUR = TimeUnit.HOURS.toNanos(1);
  /** Storm's default level-1 count, and the topology's level-2 count. */
  private static final int SPINS = 1;
  private static final int SHORT_PARKS = 100;
  private static final Duration HANG = Duration.ofSeconds(30);

  private final Map<Integer, Doorbell> bells = Doorbell.of(TOPOLOGY);

  @AfterEach
  void takeDown() {
    for (int task : Doorbell.hung(TOPOLOGY).keySet()) {
      Doorbell.takeDown(TOPOLOGY, bells, task);
    }
  }

  private static DoorbellWait idle() {
    DoorbellWait w = new DoorbellWait();
    w.prepare(Map.of(Config.TOPOLOGY_BOLT_WAIT_PROGRESSIVE_LEVEL1_COUNT, SPINS,
        Config.TOPOLOGY_BOLT_WAIT_PROGRESSIVE_LEVEL2_COUNT, SHORT_PARKS),
        WaitSituation.BOLT_WAIT);
    return w;
  }

  private static <T> T onItsOwnThread(Callable<T> scenario) {
    FutureTask<T> f = new FutureTask<>(scenario);
    new Thread(f, "idle-executor").start();
    return assertTimeoutPreemptively(HANG, () -> f.get());
  }

  @Test
  void aThreadParkedOnItsBellWakesWhenItsTaskIsRung() {
    AtomicReference<Thread> parked = new AtomicReference<>();
    FutureTask<Integer> woken = new FutureTask<>(() -> {
      Doorbell.hang(bells, 7, HOUR);
      parked.set(Thread.currentThread());
      return idle().idle(0);
    });
    new Thread(woken, "idle-executor").start();
    assertTimeoutPreemptively(HANG, () -> {
      while (parked.get() == null || parked.get().getState() != Thread.State.TIMED_WAITING) {
        Thread.onSpinWait();
      }
      Doorbell.ring(bells, 8); // another task's bell
      Doorbell.ring(bells, 7);
      assertEquals(1, woken.get(), "rung: on to the short parks, where its tuple comes");
    });
  }

  @Test
  void aRingBeforeTheWaitIsNotLost() {
    assertEquals(1, onItsOwnThread(() -> {
      Doorbell.hang(bells, 3, HOUR);
      Doorbell.ring(bells, 3);
      return idle().idle(0);
    }));
  }

  @Test
  void aRungThreadPollsInShortParksThenParksOnItsBellAgain() {
    int[] counters = onItsOwnThread(() -> {
      Doorbell.hang(bells, 3, TimeUnit.MILLISECONDS.toNanos(1));
      DoorbellWait w = idle();
      return new int[] {w.idle(1), w.idle(DoorbellWait.RUNG_PARKS),
          w.idle(DoorbellWait.RUNG_PARKS + 1)};
    });
    assertEquals(2, counters[0], "a short park");
    assertEquals(DoorbellWait.RUNG_PARKS + 1, counters[1], "the last short park");
    assertEquals(DoorbellWait.RUNG_PARKS + 1, counters[2],
        "on the bell: not rung, the wait ran out");
  }

  @Test
  void aThreadWithoutABellWaitsAsStormsProgressiveWait() {
    Doorbell.ring(bells, 5); // nobody's bell: nothing happens
    int[] counters = onItsOwnThread(() -> {
      DoorbellWait w = idle();
      return new int[] {w.idle(0), w.idle(1), w.idle(SPINS + SHORT_PARKS)};
    });
    assertEquals(1, counters[0], "a spin");
    assertEquals(2, counters[1], "a short park");
    assertEquals(SPINS + SHORT_PARKS + 1, counters[2], "a 1 ms sleep");
  }

  @Test
  void aTaskTakenDownIsRungNoMore() {
    assertEquals(Map.of(4, HOUR), onItsOwnThread(() -> {
      Doorbell.hang(bells, 4, HOUR);
      return Doorbell.hung(TOPOLOGY);
    }));
    Doorbell.takeDown(TOPOLOGY, bells, 4);
    assertEquals(Map.of(), Doorbell.hung(TOPOLOGY));
  }
}
