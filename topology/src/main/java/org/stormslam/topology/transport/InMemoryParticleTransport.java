package org.stormslam.topology.transport;

import java.util.ArrayList;
import java.util.List;
import java.util.Map;
import java.util.concurrent.BlockingQueue;
import java.util.concurrent.ConcurrentHashMap;
import java.util.concurrent.CopyOnWriteArrayList;
import org.stormslam.topology.broker.TransportException;
import org.stormslam.topology.messages.MessageChecks;

/**
 * A {@link ParticleTransport} inside one JVM, with the AMQP transport's semantics: task
 * queues hold messages until their task subscribes, a broadcast reaches the subscriptions of
 * the moment (none: "not routed", as a mandatory AMQP publish), a full sink is an error.
 * Sessions live in a JVM-wide hub, so the bolts of a LocalCluster topology (one worker) and
 * plain test code find each other by session id. Not for a multi-worker cluster.
 */
public final class InMemoryParticleTransport implements ParticleTransport {

  private static final Map<String, Hub> HUBS = new ConcurrentHashMap<>();

  /** One session's queues and subscribers. */
  private static final class Hub {
    final List<BlockingQueue<byte[]>> assignmentSinks = new CopyOnWriteArrayList<>();
    final TaskQueue[] tasks;

    Hub(int taskCount) {
      tasks = new TaskQueue[taskCount];
      for (int t = 0; t < taskCount; t++) {
        tasks[t] = new TaskQueue();
      }
    }
  }

  /** Messages for one task: buffered until it subscribes, then handed to its sink. */
  private static final class TaskQueue {
    final List<byte[]> buffered = new ArrayList<>();
    BlockingQueue<byte[]> sink;

    synchronized void put(byte[] payload, String what) throws TransportException {
      if (sink == null) {
        buffered.add(payload);
      } else if (!sink.offer(payload)) {
        throw new TransportException(what + ": the receiver's queue is full");
      }
    }

    synchronized void subscribe(BlockingQueue<byte[]> s) throws TransportException {
      if (sink != null) {
        throw new TransportException("the task already has a subscriber");
      }
      for (byte[] b : buffered) {
        if (!s.offer(b)) {
          throw new TransportException("the subscriber's queue is full");
        }
      }
      buffered.clear();
      sink = s;
    }

    synchronized void unsubscribe(BlockingQueue<byte[]> s) {
      if (sink == s) {
        sink = null;
      }
    }
  }

  private final String session;
  private final Hub hub;
  private final List<Subscription> subscriptions = new CopyOnWriteArrayList<>();

  private InMemoryParticleTransport(String session, Hub hub) {
    this.session = session;
    this.hub = hub;
  }

  /** Joins (or creates) the session's hub; every participant must agree on the task count. */
  public static InMemoryParticleTransport open(String session, int taskCount)
      throws TransportException {
    MessageChecks.session(session);
    if (taskCount < 1) {
      throw new IllegalArgumentException("need at least one task, got " + taskCount);
    }
    Hub hub = HUBS.computeIfAbsent(session, s -> new Hub(taskCount));
    if (hub.tasks.length != taskCount) {
      throw new TransportException("session " + session + " has " + hub.tasks.length
          + " tasks, not " + taskCount);
    }
    return new InMemoryParticleTransport(session, hub);
  }

  @Override
  public void broadcastAssignment(byte[] payload) throws TransportException {
    if (hub.assignmentSinks.isEmpty()) {
      throw new TransportException("assignment broadcast in session " + session
          + " not routed: no subscriber");
    }
    for (BlockingQueue<byte[]> sink : hub.assignmentSinks) {
      if (!sink.offer(payload.clone())) {
        throw new TransportException("assignment broadcast in session " + session
            + ": a subscriber's queue is full");
      }
    }
  }

  @Override
  public void sendToTask(int taskId, byte[] payload) throws TransportException {
    checkTask(taskId);
    hub.tasks[taskId].put(payload.clone(), "message to task " + taskId + " in session " + session);
  }

  @Override
  public Subscription subscribeAssignments(BlockingQueue<byte[]> sink) {
    hub.assignmentSinks.add(sink);
    return remember(() -> hub.assignmentSinks.remove(sink));
  }

  @Override
  public Subscription subscribeTask(int taskId, BlockingQueue<byte[]> sink)
      throws TransportException {
    checkTask(taskId);
    TaskQueue q = hub.tasks[taskId];
    q.subscribe(sink);
    return remember(() -> q.unsubscribe(sink));
  }

  private Subscription remember(Subscription s) {
    subscriptions.add(s);
    return s;
  }

  @Override
  public void deleteSession() {
    HUBS.remove(session, hub);
  }

  /** Whether any participant still holds the session (for tests of clean-up). */
  public static boolean exists(String session) {
    return HUBS.containsKey(session);
  }

  private void checkTask(int taskId) {
    if (taskId < 0 || taskId >= hub.tasks.length) {
      throw new IllegalArgumentException(
          "task " + taskId + " outside [0, " + hub.tasks.length + ")");
    }
  }

  @Override
  public void close() {
    subscriptions.forEach(Subscription::close);
    subscriptions.clear();
  }
}
