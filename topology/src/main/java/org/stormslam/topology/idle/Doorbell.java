package org.stormslam.topology.idle;

import java.util.Map;
import java.util.TreeMap;
import java.util.concurrent.ConcurrentHashMap;
import java.util.concurrent.locks.LockSupport;

/**
 * The bells of one JVM's executor threads, by topology and task: a thread hangs its task's bell,
 * parks on it while idle, and whoever sends that task a tuple rings it. Pure Java; the Storm
 * side is {@link DoorbellHook} (hangs and rings) and {@link DoorbellWait} (parks).
 *
 * <p>A ring never carries data: a lost or early one costs latency (at most the bell's longest
 * wait), never a tuple.
 */
public final class Doorbell {

  private static final Map<String, Map<Integer, Doorbell>> BELLS = new ConcurrentHashMap<>();
  private static final ThreadLocal<Doorbell> OWN = new ThreadLocal<>();

  private final Thread thread;
  private final long longestNanos;
  private volatile boolean rung;

  private Doorbell(Thread thread, long longestNanos) {
    this.thread = thread;
    this.longestNanos = longestNanos;
  }

  /** The bells of one topology's tasks in this JVM (its hooks keep the map: no lookup per ring). */
  static Map<Integer, Doorbell> of(String topology) {
    return BELLS.computeIfAbsent(topology, t -> new ConcurrentHashMap<>());
  }

  /**
   * Hangs the calling thread's bell for {@code task} of {@code topology}: from now on, while
   * idle, it parks on it at most {@code longestNanos} at a time. The bell, for whoever else is
   * to ring it.
   */
  public static Doorbell hang(String topology, int task, long longestNanos) {
    return hang(of(topology), task, longestNanos);
  }

  static Doorbell hang(Map<Integer, Doorbell> bells, int task, long longestNanos) {
    Doorbell bell = new Doorbell(Thread.currentThread(), longestNanos);
    OWN.set(bell);
    bells.put(task, bell);
    return bell;
  }

  /** Takes {@code task}'s bell down (its task is shut down). */
  static void takeDown(String topology, Map<Integer, Doorbell> bells, int task) {
    bells.remove(task);
    if (bells.isEmpty()) {
      BELLS.remove(topology, bells);
    }
  }

  /** Wakes the thread of {@code task}, if it runs in this JVM and has hung its bell. */
  static void ring(Map<Integer, Doorbell> bells, Integer task) {
    Doorbell bell = task == null ? null : bells.get(task);
    if (bell != null) {
      bell.ring();
    }
  }

  /** Wakes the thread of each task of the topology in this JVM that has hung its bell. */
  static void ringAll(Map<Integer, Doorbell> bells) {
    for (Doorbell bell : bells.values()) {
      bell.ring();
    }
  }

  /** Wakes this bell's thread (or makes its next wait return at once). */
  public void ring() {
    rung = true;
    LockSupport.unpark(thread);
  }

  /** The calling thread's bell, or null when it has hung none. */
  static Doorbell own() {
    return OWN.get();
  }

  /**
   * Parks this bell's thread (the caller) until the bell rings or its longest wait passes (a
   * ring since its last wait counts at once). Whether it was rung.
   */
  boolean await() {
    if (!rung) {
      LockSupport.parkNanos(longestNanos);
    }
    boolean rang = rung;
    rung = false;
    return rang;
  }

  /** The bells hung in this JVM for {@code topology}'s tasks: task → its longest wait in ns. */
  public static Map<Integer, Long> hung(String topology) {
    Map<Integer, Long> longest = new TreeMap<>();
    BELLS.getOrDefault(topology, Map.of()).forEach((task, bell) ->
        longest.put(task, bell.longestNanos));
    return longest;
  }
}
