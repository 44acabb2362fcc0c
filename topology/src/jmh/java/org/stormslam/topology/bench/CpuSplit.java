package org.stormslam.topology.bench;

import java.lang.management.CompilationMXBean;
import java.lang.management.ManagementFactory;
import java.lang.management.ThreadInfo;
import java.lang.management.ThreadMXBean;
import java.util.ArrayList;
import java.util.Comparator;
import java.util.HashMap;
import java.util.List;
import java.util.Map;
import java.util.concurrent.Executors;
import java.util.concurrent.ScheduledExecutorService;
import java.util.concurrent.TimeUnit;
import java.util.function.IntSupplier;
import org.stormslam.topology.ids.Components;

/**
 * Where the CPU of one measured topology run goes, sampled inside the JVM — local mode runs every
 * part in it: the ScanMatcher tasks' executor threads against all the rest (the other bolts and
 * the spout, Storm's and the embedded broker's and ZooKeeper's threads, the test gateway, the
 * JIT compiler, the GC), which shares the cores with the tasks; of the rest, the JIT's time on
 * its own. Counted only while the tasks compute — from the last sample before their CPU starts
 * to grow to the last in which it grows — so a topology's start and shutdown are left out.
 */
final class CpuSplit {

  /** CPU ms of the tasks, of the rest and of the JIT (part of the rest) over some readings. */
  record Share(double taskCpuMs, double otherCpuMs, double jitMs, int steps) {

    /** The median of some rounds' shares by their CPU per reading, tasks and rest together. */
    static Share medianOf(List<Share> rounds) {
      List<Share> sorted = new ArrayList<>(rounds);
      sorted.sort(Comparator.comparingDouble(s -> s.taskPerStep() + s.otherPerStep()));
      return sorted.get(sorted.size() / 2);
    }

    double taskPerStep() {
      return perStep(taskCpuMs);
    }

    double otherPerStep() {
      return perStep(otherCpuMs);
    }

    double jitPerStep() {
      return perStep(jitMs);
    }

    private double perStep(double ms) {
      return steps == 0 ? Double.NaN : ms / steps;
    }
  }

  private static final long PERIOD_MS = 50;
  /** The tasks' CPU growing by more than this share of one core in a period: they compute. */
  private static final double COMPUTING = 0.1;
  /** Executor threads are named Thread-N-COMPONENT-executor[…]. */
  private static final String TASK_THREAD = "-" + Components.SCAN_MATCHER + "-executor";
  private static final ThreadMXBean THREADS = ManagementFactory.getThreadMXBean();
  private static final com.sun.management.OperatingSystemMXBean OS =
      (com.sun.management.OperatingSystemMXBean) ManagementFactory.getOperatingSystemMXBean();
  private static final CompilationMXBean JIT = ManagementFactory.getCompilationMXBean();

  private record Sample(long processCpuNs, long taskCpuNs, long jitMs) {

    static Sample now(long taskCpuNs) {
      return new Sample(OS.getProcessCpuTime(), taskCpuNs, JIT.getTotalCompilationTime());
    }
  }

  /** Thread id → whether it is a ScanMatcher task's thread; names are looked up once. */
  private final Map<Long, Boolean> isTask = new HashMap<>();
  private final List<Sample> samples = new ArrayList<>();
  private final ScheduledExecutorService timer = Executors.newSingleThreadScheduledExecutor(r -> {
    Thread t = new Thread(r, "bench-cpu-split");
    t.setDaemon(true);
    return t;
  });

  private CpuSplit() {
    timer.scheduleAtFixedRate(this::sample, 0, PERIOD_MS, TimeUnit.MILLISECONDS);
  }

  /** Starts sampling the topology's threads; {@link #share} stops it. */
  static CpuSplit start() {
    return new CpuSplit();
  }

  /**
   * Runs {@code work} on this thread: its CPU as the task's, the rest of the process's meanwhile
   * as the other, over the readings {@code work} says it processed.
   */
  static Share onThisThread(IntSupplier work) {
    Sample before = Sample.now(THREADS.getCurrentThreadCpuTime());
    int steps = work.getAsInt();
    return between(before, Sample.now(THREADS.getCurrentThreadCpuTime()), steps);
  }

  /** Stops sampling: the CPU of the computing window, over the {@code steps} readings processed. */
  Share share(int steps) {
    timer.shutdownNow();
    try {
      timer.awaitTermination(1, TimeUnit.SECONDS);
    } catch (InterruptedException e) {
      Thread.currentThread().interrupt();
    }
    long computing = (long) (COMPUTING * TimeUnit.MILLISECONDS.toNanos(PERIOD_MS));
    synchronized (samples) {
      int first = -1;
      int last = -1;
      for (int i = 1; i < samples.size(); i++) {
        if (samples.get(i).taskCpuNs - samples.get(i - 1).taskCpuNs > computing) {
          first = first < 0 ? i - 1 : first;
          last = i;
        }
      }
      return first < 0 ? new Share(0, 0, 0, steps)
          : between(samples.get(first), samples.get(last), steps);
    }
  }

  private static Share between(Sample a, Sample b, int steps) {
    double task = (b.taskCpuNs - a.taskCpuNs) / 1e6;
    return new Share(task, (b.processCpuNs - a.processCpuNs) / 1e6 - task, b.jitMs - a.jitMs,
        steps);
  }

  private void sample() {
    long task = 0;
    for (long id : THREADS.getAllThreadIds()) {
      if (isTask.computeIfAbsent(id, CpuSplit::namedAsTask)) {
        task += Math.max(0, THREADS.getThreadCpuTime(id)); // -1: the thread has just ended
      }
    }
    Sample s = Sample.now(task);
    synchronized (samples) {
      samples.add(s);
    }
  }

  private static boolean namedAsTask(long id) {
    ThreadInfo info = THREADS.getThreadInfo(id);
    return info != null && info.getThreadName().contains(TASK_THREAD);
  }
}
