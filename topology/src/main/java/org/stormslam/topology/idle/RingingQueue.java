package org.stormslam.topology.idle;

import java.util.concurrent.LinkedBlockingQueue;
import java.util.concurrent.TimeUnit;

/**
 * A bounded queue that rings a {@link Doorbell} each time an element goes in: how a spout's
 * input, filled on another thread (the broker client's), wakes the spout's idle thread.
 */
public final class RingingQueue<E> extends LinkedBlockingQueue<E> {

  private static final long serialVersionUID = 1L;

  private final transient Doorbell bell;

  public RingingQueue(int capacity, Doorbell bell) {
    super(capacity);
    this.bell = bell;
  }

  @Override
  public boolean offer(E e) {
    return rung(super.offer(e));
  }

  @Override
  public boolean offer(E e, long timeout, TimeUnit unit) throws InterruptedException {
    return rung(super.offer(e, timeout, unit));
  }

  @Override
  public void put(E e) throws InterruptedException {
    super.put(e);
    bell.ring();
  }

  private boolean rung(boolean in) {
    if (in) {
      bell.ring();
    }
    return in;
  }
}
