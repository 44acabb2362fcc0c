package org.stormslam.core.bench;

import java.util.ArrayList;
import java.util.List;
import java.util.Locale;
import java.util.concurrent.ExecutorService;
import java.util.concurrent.Executors;
import java.util.concurrent.Future;

/**
 * What two threads of pure arithmetic (no memory, nothing shared) get done here compared with
 * one: the ceiling of any two-thread speed-up on this machine at this moment (a VM's two vCPUs
 * need not be two free cores). The serial core's and the topology's benchmarks print it beside
 * their own figures.
 */
public final class CpuProbe {

  private static final long ITERATIONS = 100_000_000L;
  /**
   * Pairs of one-thread and two-thread runs whose ratios are taken the median of: one pair
   * (~0.3 s) read anywhere from 1.65 to 1.98 on this VM minutes apart.
   */
  private static final int PAIRS = 5;

  private CpuProbe() {}

  /**
   * Prints the probe as {@code cpu-probe-2-threads,RATIO}, for a benchmark outside a JVM of
   * ours ({@code tools/bench-core.sh --main CpuProbe}: beside the cluster's workers).
   */
  public static void main(String[] args) throws Exception {
    System.out.printf(Locale.ROOT, "cpu-probe-2-threads,%.2f%n", twoThreadSpeedUp());
  }

  /**
   * One thread's time over two threads' time for twice the work (2.0 = two free cores), the
   * median over {@link #PAIRS} pairs measured back to back.
   */
  public static double twoThreadSpeedUp() throws Exception {
    ExecutorService pool = Executors.newFixedThreadPool(2);
    try {
      for (int k = 0; k < 3; k++) { // until the JIT has compiled the loop
        pool.submit(() -> arithmetic(ITERATIONS)).get();
      }
      List<Double> ratios = new ArrayList<>();
      for (int pair = 0; pair < PAIRS; pair++) {
        long t0 = System.nanoTime();
        pool.submit(() -> arithmetic(ITERATIONS)).get();
        long one = System.nanoTime() - t0;
        t0 = System.nanoTime();
        Future<Double> a = pool.submit(() -> arithmetic(ITERATIONS));
        Future<Double> b = pool.submit(() -> arithmetic(ITERATIONS));
        a.get();
        b.get();
        ratios.add(2.0 * one / (System.nanoTime() - t0));
      }
      return Median.of(ratios);
    } finally {
      pool.shutdown();
    }
  }

  /** Eight independent multiply-add chains: keeps one core's floating-point units busy. */
  private static double arithmetic(long n) {
    double a0 = 1, a1 = 1, a2 = 1, a3 = 1, a4 = 1, a5 = 1, a6 = 1, a7 = 1;
    double m = 0.9999999999;
    double c = 1e-9;
    for (long i = 0; i < n; i++) {
      a0 = a0 * m + c;
      a1 = a1 * m + c;
      a2 = a2 * m + c;
      a3 = a3 * m + c;
      a4 = a4 * m + c;
      a5 = a5 * m + c;
      a6 = a6 * m + c;
      a7 = a7 * m + c;
    }
    return a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7;
  }
}
