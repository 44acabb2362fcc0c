package org.stormslam.topology.checkpoint;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertNull;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.ArrayList;
import java.util.HashSet;
import java.util.LinkedHashMap;
import java.util.List;
import java.util.Map;
import java.util.Set;
import java.util.SplittableRandom;
import java.util.concurrent.ExecutorService;
import java.util.concurrent.Executors;
import java.util.concurrent.Future;
import java.util.concurrent.atomic.AtomicLong;
import org.junit.jupiter.api.AfterEach;
import org.junit.jupiter.api.Test;

/**
 * What every {@link CheckpointStore} must do, run against each implementation: a key → bytes
 * table per session, values copied in and out, its size kept, safe from several threads.
 */
abstract class CheckpointStoreContract {

  private static final AtomicLong SESSIONS = new AtomicLong();

  /** Sessions of this test, removed after it (a shared server outlives the test). */
  private final List<String> sessions = new ArrayList<>();

  abstract CheckpointStore store();

  String newSession() {
    String s = "contract-" + ProcessHandle.current().pid() + "-" + SESSIONS.incrementAndGet();
    sessions.add(s);
    return s;
  }

  @AfterEach
  void removeSessions() {
    sessions.forEach(store()::deleteSession);
  }

  static byte[] bytes(int n, long seed) {
    byte[] b = new byte[n];
    new SplittableRandom(seed).nextBytes(b);
    return b;
  }

  @Test
  void aValuePutIsTheValueGot() {
    String s = newSession();
    byte[] v = bytes(100, 1);
    store().put(s, "patch.7", v);
    assertArrayEquals(v, store().get(s, "patch.7"));
    assertTrue(store().has(s, "patch.7"));
  }

  @Test
  void aKeyNeverPutHasNoValue() {
    String s = newSession();
    assertNull(store().get(s, "task.4.0"));
    assertFalse(store().has(s, "task.4.0"));
    assertEquals(Set.of(), store().keys(s));
    assertEquals(0, store().bytes(s));
  }

  @Test
  void anEmptyValueIsAValue() {
    String s = newSession();
    store().put(s, "complete", new byte[0]);
    assertTrue(store().has(s, "complete"));
    assertArrayEquals(new byte[0], store().get(s, "complete"));
  }

  @Test
  void aSecondPutReplacesTheValueAndItsSize() {
    String s = newSession();
    store().put(s, "complete", bytes(8, 1));
    store().put(s, "complete", bytes(3, 2));
    assertArrayEquals(bytes(3, 2), store().get(s, "complete"));
    assertEquals(3, store().bytes(s));
  }

  @Test
  void deleteRemovesOneKeyAndItsBytes() {
    String s = newSession();
    store().put(s, "patch.1", bytes(10, 1));
    store().put(s, "patch.2", bytes(20, 2));
    store().delete(s, "patch.1");
    store().delete(s, "patch.99"); // absent: nothing happens
    assertFalse(store().has(s, "patch.1"));
    assertNull(store().get(s, "patch.1"));
    assertEquals(Set.of("patch.2"), store().keys(s));
    assertEquals(20, store().bytes(s));
  }

  @Test
  void manyKeysPutAndDeletedAtOnceAreAsOneByOne() {
    String s = newSession();
    Map<String, byte[]> values = new LinkedHashMap<>();
    for (int k = 0; k < 1200; k++) {
      values.put("patch." + k, bytes(10 + k % 7, k));
    }
    store().put(s, "patch.0", bytes(99, 1)); // replaced by the batch
    store().putAll(s, values);
    assertEquals(values.keySet(), store().keys(s));
    assertArrayEquals(bytes(10, 0), store().get(s, "patch.0"));
    List<String> drop = new ArrayList<>();
    long kept = 0;
    for (int k = 0; k < 1200; k++) {
      if (k % 3 == 0) {
        kept += 10 + k % 7;
      } else {
        drop.add("patch." + k);
      }
    }
    drop.add("patch.absent");
    store().deleteAll(s, drop);
    assertEquals(400, store().keys(s).size());
    assertEquals(kept, store().bytes(s));
  }

  @Test
  void keysAndBytesAreTheSessionsContents() {
    String s = newSession();
    store().put(s, "patch.1", bytes(10, 1));
    store().put(s, "task.4.0", bytes(300, 2));
    store().put(s, "resampler.4", bytes(7, 3));
    assertEquals(Set.of("patch.1", "task.4.0", "resampler.4"), store().keys(s));
    assertEquals(317, store().bytes(s));
  }

  @Test
  void deleteSessionRemovesEverythingOfTheSession() {
    String s = newSession();
    store().put(s, "patch.1", bytes(10, 1));
    store().put(s, "complete", bytes(8, 2));
    store().deleteSession(s);
    assertEquals(Set.of(), store().keys(s));
    assertEquals(0, store().bytes(s));
    assertNull(store().get(s, "complete"));
    store().deleteSession(s); // twice: nothing happens
  }

  @Test
  void theSessionsAreThoseWithSomethingStored() {
    String a = newSession();
    String b = newSession();
    store().put(a, "scan.0", bytes(10, 1));
    store().put(b, "scan.0", bytes(10, 2));
    assertTrue(store().sessions().containsAll(Set.of(a, b)), "listed: " + store().sessions());
    store().deleteSession(a);
    assertFalse(store().sessions().contains(a), "an ended session is not listed");
    assertTrue(store().sessions().contains(b));
  }

  @Test
  void sessionsAreIsolated() {
    String a = newSession();
    String b = newSession();
    store().put(a, "patch.1", bytes(10, 1));
    store().put(b, "patch.1", bytes(20, 2));
    store().deleteSession(a);
    assertArrayEquals(bytes(20, 2), store().get(b, "patch.1"));
    assertEquals(Set.of("patch.1"), store().keys(b));
    assertEquals(20, store().bytes(b));
    assertNull(store().get(a, "patch.1"));
  }

  @Test
  void valuesAreCopiesInAndOut() {
    String s = newSession();
    byte[] v = bytes(16, 1);
    store().put(s, "patch.1", v);
    v[0]++;
    byte[] got = store().get(s, "patch.1");
    assertArrayEquals(bytes(16, 1), got, "changing the array put changes nothing stored");
    got[1]++;
    assertArrayEquals(bytes(16, 1), store().get(s, "patch.1"),
        "changing the array got changes nothing stored");
  }

  @Test
  void largeValuesOfSeveralMegabytesRoundTrip() {
    String s = newSession();
    byte[] v = bytes(6 << 20, 5);
    store().put(s, "task.24.0", v);
    assertArrayEquals(v, store().get(s, "task.24.0"));
    assertEquals(v.length, store().bytes(s));
  }

  @Test
  void putsFromSeveralThreadsAtOnceAreAllKept() throws Exception {
    String s = newSession();
    int threads = 4;
    int each = 50;
    ExecutorService pool = Executors.newFixedThreadPool(threads);
    try {
      List<Future<?>> done = new ArrayList<>();
      for (int t = 0; t < threads; t++) {
        int task = t;
        done.add(pool.submit(() -> {
          for (int k = 0; k < each; k++) {
            store().put(s, "patch." + task + "." + k, bytes(100 + k, task * 1000L + k));
          }
        }));
      }
      for (Future<?> f : done) {
        f.get();
      }
    } finally {
      pool.shutdownNow();
    }
    Set<String> expected = new HashSet<>();
    long size = 0;
    for (int t = 0; t < threads; t++) {
      for (int k = 0; k < each; k++) {
        expected.add("patch." + t + "." + k);
        size += 100 + k;
        assertArrayEquals(bytes(100 + k, t * 1000L + k), store().get(s, "patch." + t + "." + k));
      }
    }
    assertEquals(expected, store().keys(s));
    assertEquals(size, store().bytes(s));
  }
}
