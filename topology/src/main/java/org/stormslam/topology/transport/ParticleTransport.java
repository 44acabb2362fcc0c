package org.stormslam.topology.transport;

import java.time.Duration;
import java.util.concurrent.BlockingQueue;
import org.stormslam.topology.broker.TransportException;

/**
 * How the step protocol moves bytes between the resampler and the ScanMatcher tasks of one
 * session: assignment broadcasts (to every subscriber) and direct messages to one task (particle
 * values, map transfers). Payloads are opaque (Kryo-encoded messages that carry their session
 * and step, so a receiver can tell stale and duplicate ones apart).
 *
 * <p>Contract: a message sent to a task is kept until that task subscribes (tasks may start
 * later than their senders); a broadcast reaches the subscriptions that exist when it is sent;
 * a send that cannot be delivered fails with a {@link TransportException} within the timeout
 * the transport was opened with; subscribers' sinks are filled on the transport's own threads,
 * which never touch particle state. Sending is done from one thread per transport.
 *
 * <p>Implementations: {@link AmqpParticleTransport} (RabbitMQ or the embedded Qpid broker;
 * what runs on a cluster), {@link InMemoryParticleTransport} (one JVM: unit tests and the
 * broker-free distributed ≡ serial tests) and {@link FaultInjectingTransport} (drops,
 * duplicates, delays and reorders another transport's messages, seeded).
 */
public interface ParticleTransport extends AutoCloseable {

  /** Sends to every assignment subscriber of the session. */
  void broadcastAssignment(byte[] payload) throws TransportException;

  /** Sends to task {@code taskId} only. */
  void sendToTask(int taskId, byte[] payload) throws TransportException;

  /** Delivers every later assignment broadcast of the session to {@code sink}. */
  Subscription subscribeAssignments(BlockingQueue<byte[]> sink) throws TransportException;

  /** Delivers the messages sent to task {@code taskId} (also those sent before) to {@code sink}. */
  Subscription subscribeTask(int taskId, BlockingQueue<byte[]> sink) throws TransportException;

  /** Removes what the session left on the transport (its queues). Best effort. */
  void deleteSession();

  /** Closes this participant's connection and subscriptions (the session stays). */
  @Override
  void close();

  /** A running subscription; closing it stops the deliveries. */
  interface Subscription extends AutoCloseable {
    @Override
    void close();
  }

  /** Opens the transport of one session for one participant. */
  @FunctionalInterface
  interface Opener {
    ParticleTransport open(String session, int taskCount, Duration timeout)
        throws TransportException;
  }
}
