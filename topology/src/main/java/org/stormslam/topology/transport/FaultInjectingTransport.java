package org.stormslam.topology.transport;

import java.util.HashMap;
import java.util.Map;
import java.util.concurrent.BlockingQueue;
import java.util.concurrent.Executors;
import java.util.concurrent.ScheduledExecutorService;
import java.util.concurrent.TimeUnit;
import java.util.concurrent.atomic.AtomicLong;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.core.random.CounterRng;
import org.stormslam.topology.broker.TransportException;

/**
 * Wraps a {@link ParticleTransport} and drops, duplicates, delays or reorders the messages it
 * sends, as a {@link FaultPlan} says — for tests and drills of the step protocol's
 * (session, step) checks and timeouts. The faults are seeded: the k-th message this
 * participant sends meets the fault that {@code CounterRng(seed, k, participant)} draws, so a
 * run can be repeated fault for fault. Receiving is not touched.
 */
public final class FaultInjectingTransport implements ParticleTransport {

  private static final Logger LOG = LoggerFactory.getLogger(FaultInjectingTransport.class);
  /** The destination key of broadcasts (tasks are 0 … p−1). */
  private static final int BROADCAST = -1;

  private final ParticleTransport inner;
  private final FaultPlan plan;
  private final long participant;
  private final ScheduledExecutorService later;
  private final Map<Integer, byte[]> heldForReorder = new HashMap<>();
  private long sent;
  private final AtomicLong dropped = new AtomicLong();
  private final AtomicLong duplicated = new AtomicLong();
  private final AtomicLong delayed = new AtomicLong();
  private final AtomicLong reordered = new AtomicLong();

  /**
   * @param participant who sends through this transport (a task id, or −1 for the resampler):
   *     keys the fault draws, so that participants meet different faults
   */
  public FaultInjectingTransport(ParticleTransport inner, FaultPlan plan, long participant) {
    this.inner = inner;
    this.plan = plan;
    this.participant = participant;
    this.later = Executors.newSingleThreadScheduledExecutor(r -> {
      Thread t = new Thread(r, "stormslam-fault-injection");
      t.setDaemon(true);
      return t;
    });
  }

  @Override
  public void broadcastAssignment(byte[] payload) throws TransportException {
    send(BROADCAST, payload);
  }

  @Override
  public void sendToTask(int taskId, byte[] payload) throws TransportException {
    send(taskId, payload);
  }

  private void send(int destination, byte[] payload) throws TransportException {
    CounterRng rng = new CounterRng(plan.seed(), sent++, participant);
    double u = rng.nextDouble();
    byte[] overtaken;
    synchronized (this) {
      overtaken = heldForReorder.remove(destination);
    }
    if (u < plan.drop()) {
      dropped.incrementAndGet();
    } else if ((u -= plan.drop()) < plan.duplicate()) {
      duplicated.incrementAndGet();
      deliver(destination, payload);
      deliver(destination, payload);
    } else if ((u -= plan.duplicate()) < plan.delay()) {
      delayed.incrementAndGet();
      later.schedule(() -> deliverQuietly(destination, payload), plan.delayMs(),
          TimeUnit.MILLISECONDS);
    } else if ((u -= plan.delay()) < plan.reorder() && overtaken == null) {
      reordered.incrementAndGet();
      synchronized (this) {
        heldForReorder.put(destination, payload);
      }
      // nothing may follow it: then it goes after delayMs
      later.schedule(() -> releaseHeld(destination, payload), plan.delayMs(),
          TimeUnit.MILLISECONDS);
    } else {
      deliver(destination, payload);
    }
    if (overtaken != null) {
      deliver(destination, overtaken);
    }
  }

  private void releaseHeld(int destination, byte[] payload) {
    boolean still;
    synchronized (this) {
      still = heldForReorder.remove(destination, payload);
    }
    if (still) {
      deliverQuietly(destination, payload);
    }
  }

  private void deliver(int destination, byte[] payload) throws TransportException {
    // the inner transport has one sending thread's contract; delayed sends come from another
    synchronized (inner) {
      if (destination == BROADCAST) {
        inner.broadcastAssignment(payload);
      } else {
        inner.sendToTask(destination, payload);
      }
    }
  }

  private void deliverQuietly(int destination, byte[] payload) {
    try {
      deliver(destination, payload);
    } catch (TransportException | RuntimeException e) {
      LOG.debug("a delayed message was not delivered: {}", e.getMessage());
    }
  }

  /** Messages dropped, duplicated, delayed, reordered so far. */
  public long[] faults() {
    return new long[] {dropped.get(), duplicated.get(), delayed.get(), reordered.get()};
  }

  @Override
  public Subscription subscribeAssignments(BlockingQueue<byte[]> sink) throws TransportException {
    return inner.subscribeAssignments(sink);
  }

  @Override
  public Subscription subscribeTask(int taskId, BlockingQueue<byte[]> sink)
      throws TransportException {
    return inner.subscribeTask(taskId, sink);
  }

  @Override
  public void deleteSession() {
    inner.deleteSession();
  }

  @Override
  public void close() {
    later.shutdownNow();
    inner.close();
  }
}
