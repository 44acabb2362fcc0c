package org.stormslam.core.map;

/**
 * Hands out patch ids that are unique across every process of a run: the top 16 bits name the
 * allocating task ({@code namespace}), the lower 48 bits count. The serial core uses namespace 0;
 * each ScanMatcher task uses its own. Not thread-safe: one allocator per owning thread.
 */
public final class PatchIds {

  private static final int COUNTER_BITS = 48;

  private final long base;
  private long next;

  public PatchIds(int namespace) {
    if (namespace < 0 || namespace > 0xFFFF) {
      throw new IllegalArgumentException("patch id namespace outside [0, 65535]: " + namespace);
    }
    this.base = (long) namespace << COUNTER_BITS;
  }

  /**
   * Never hands out {@code id} or a lower one of this namespace: an allocator that starts again
   * (a restarted task) must not repeat the ids its earlier self handed out and that particles
   * still hold.
   */
  public void skipPast(long id) {
    if ((id & ~((1L << COUNTER_BITS) - 1)) == base) {
      next = Math.max(next, (id & ((1L << COUNTER_BITS) - 1)) + 1);
    }
  }

  public long next() {
    if (next == (1L << COUNTER_BITS)) {
      throw new IllegalStateException("patch id space exhausted");
    }
    return base | next++;
  }
}
