package org.stormslam.topology.transport;

import com.rabbitmq.client.AMQP;
import com.rabbitmq.client.BuiltinExchangeType;
import com.rabbitmq.client.Channel;
import com.rabbitmq.client.Connection;
import com.rabbitmq.client.ConnectionFactory;
import java.io.IOException;
import java.time.Duration;
import java.util.concurrent.BlockingQueue;
import java.util.concurrent.TimeoutException;
import org.stormslam.topology.broker.Amqp;
import org.stormslam.topology.broker.ConfirmedPublisher;
import org.stormslam.topology.broker.TransportException;
import org.stormslam.topology.messages.MessageChecks;

/**
 * The AMQP {@link ParticleTransport} (RabbitMQ, or the embedded Qpid broker), per session: a topic exchange
 * {@code stormslam.<session>.assign} whose messages reach every subscriber (assignment
 * broadcasts), and one queue per task {@code stormslam.<session>.task.<id>}, reached through the
 * default exchange by task id (particle values, map transfers).
 *
 * <p>Payloads are opaque bytes. Publishing waits for the broker's confirm, at most the timeout,
 * and a direct message that no queue takes is an error (mandatory flag). Consumers only hand
 * the bytes to a {@link BlockingQueue}: the broker's threads never touch particle state. Every
 * broker interaction is bounded by the timeout: while the broker is away publishing fails at
 * once (the step then fails within its deadline and is redone), and the connection reconnects
 * by itself and declares the exchange, the task queues and the subscriptions again ({@link
 * Amqp#factory}). Only plain AMQP 0-9-1 declarations (no {@code x-} arguments):
 * the same code runs against RabbitMQ and the embedded Qpid broker.
 *
 * <p>Publishing is not thread-safe: one publishing thread per transport (a bolt's executor).
 */
public final class AmqpParticleTransport implements ParticleTransport {

  private static final String ASSIGNMENT_KEY = "assignment";
  private static final int PREFETCH = 64;

  private final String session;
  private final int taskCount;
  private final Duration timeout;
  private final Connection connection;
  private final ConfirmedPublisher publisher;

  private AmqpParticleTransport(
      String session, int taskCount, Duration timeout, Connection connection,
      ConfirmedPublisher publisher) {
    this.session = session;
    this.taskCount = taskCount;
    this.timeout = timeout;
    this.connection = connection;
    this.publisher = publisher;
  }

  /**
   * Connects and declares the session's exchange and its {@code taskCount} task queues
   * (idempotent: every participant may declare them).
   */
  public static AmqpParticleTransport open(
      String amqpUrl, String session, int taskCount, Duration timeout) throws TransportException {
    MessageChecks.session(session);
    if (taskCount < 1) {
      throw new IllegalArgumentException("need at least one task, got " + taskCount);
    }
    ConnectionFactory factory = Amqp.factory(amqpUrl, timeout);
    Connection connection = null;
    try {
      connection = Amqp.connect(factory, "stormslam-" + session);
      Channel channel = connection.createChannel();
      channel.exchangeDeclare(assignExchange(session), BuiltinExchangeType.TOPIC, false);
      for (int t = 0; t < taskCount; t++) {
        channel.queueDeclare(taskQueue(session, t), false, false, false, null);
      }
      ConfirmedPublisher publisher = new ConfirmedPublisher(channel, timeout);
      return new AmqpParticleTransport(session, taskCount, timeout, connection, publisher);
    } catch (Exception e) {
      if (connection != null) {
        Amqp.close(connection, timeout);
      }
      throw new TransportException(
          "cannot open the reassignment transport of session " + session + " at "
              + factory.getHost() + ":" + factory.getPort() + ": " + Amqp.describe(e), e);
    }
  }

  public static String assignExchange(String session) {
    return "stormslam." + session + ".assign";
  }

  public static String taskQueue(String session, int taskId) {
    return "stormslam." + session + ".task." + taskId;
  }

  @Override
  public void broadcastAssignment(byte[] payload) throws TransportException {
    publish(assignExchange(session), ASSIGNMENT_KEY, payload, "assignment broadcast");
  }

  @Override
  public void sendToTask(int taskId, byte[] payload) throws TransportException {
    checkTask(taskId);
    publish("", taskQueue(session, taskId), payload, "message to task " + taskId);
  }

  private void publish(String exchange, String key, byte[] payload, String what)
      throws TransportException {
    publisher.publish(exchange, key, new AMQP.BasicProperties(), payload,
        what + " in session " + session);
  }

  /**
   * Delivers every later assignment broadcast of the session to {@code sink}, through a private
   * queue that disappears with the subscription.
   */
  @Override
  public Subscription subscribeAssignments(BlockingQueue<byte[]> sink) throws TransportException {
    try {
      Channel channel = connection.createChannel();
      String queue = channel.queueDeclare().getQueue();
      channel.queueBind(queue, assignExchange(session), ASSIGNMENT_KEY);
      return Amqp.consume(channel, queue, sink, timeout, PREFETCH)::close;
    } catch (IOException | RuntimeException e) {
      throw new TransportException(
          "cannot subscribe to the assignments of session " + session + ": " + Amqp.describe(e), e);
    }
  }

  /** Delivers the messages sent to task {@code taskId} to {@code sink}. */
  @Override
  public Subscription subscribeTask(int taskId, BlockingQueue<byte[]> sink)
      throws TransportException {
    checkTask(taskId);
    try {
      return Amqp.consume(connection.createChannel(), taskQueue(session, taskId), sink, timeout,
          PREFETCH)::close;
    } catch (IOException | RuntimeException e) {
      throw new TransportException(
          "cannot subscribe to task " + taskId + " of session " + session + ": " + Amqp.describe(e), e);
    }
  }

  /**
   * Deletes the session's task queues and exchange once it is over (they are not auto-deleted:
   * a task may subscribe after messages for it were sent). Best effort: a broker that is gone
   * has deleted them already.
   */
  @Override
  public void deleteSession() {
    try {
      delete(connection, session, taskCount);
    } catch (IOException | TimeoutException | RuntimeException e) {
      // nothing left to clean up with
    }
  }

  /**
   * Deletes what a session of {@code taskCount} tasks left on the broker at {@code amqpUrl}
   * (its topology was killed before the session's end), without declaring anything first; what
   * the session deleted itself (it ended in time) is no error.
   */
  public static void deleteLeftovers(String amqpUrl, String session, int taskCount,
      Duration timeout) throws TransportException {
    ConnectionFactory factory = Amqp.factory(amqpUrl, timeout);
    Connection connection = null;
    try {
      connection = Amqp.connect(factory, "stormslam-cleanup-" + session);
      delete(connection, session, taskCount);
    } catch (Exception e) {
      throw new TransportException("cannot delete the queues of session " + session + " at "
          + factory.getHost() + ":" + factory.getPort() + ": " + Amqp.describe(e), e);
    } finally {
      if (connection != null) {
        Amqp.close(connection, timeout);
      }
    }
  }

  /**
   * The session's task queues and exchange, each deleted on a channel of its own: what is gone
   * already is no error (a broker that answers "not found" — Qpid does, RabbitMQ does not —
   * closes the channel).
   */
  private static void delete(Connection connection, String session, int taskCount)
      throws IOException, TimeoutException {
    for (int t = 0; t < taskCount; t++) {
      String queue = taskQueue(session, t);
      Amqp.deleteIfThere(connection, channel -> channel.queueDelete(queue));
    }
    Amqp.deleteIfThere(connection, channel -> channel.exchangeDelete(assignExchange(session)));
  }

  private void checkTask(int taskId) {
    if (taskId < 0 || taskId >= taskCount) {
      throw new IllegalArgumentException("task " + taskId + " outside [0, " + taskCount + ")");
    }
  }

  @Override
  public void close() {
    Amqp.close(connection, timeout);
  }
}
