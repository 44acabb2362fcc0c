package org.stormslam.topology.broker;

import com.rabbitmq.client.AMQP;
import com.rabbitmq.client.Channel;
import com.rabbitmq.client.Connection;
import com.rabbitmq.client.ConnectionFactory;
import com.rabbitmq.client.Recoverable;
import com.rabbitmq.client.RecoveryListener;
import java.io.IOException;
import java.time.Duration;
import org.stormslam.topology.messages.MessageChecks;

/**
 * Publishes wire-format replies on a session's reply queue {@code stormslam.<session>.replies}
 * (docs/gateway-protocol.md) through the default exchange, mandatory and confirmed within the
 * timeout: a gateway that is gone (its queue deleted) is an error, not a silent loss. The queue
 * is declared with the gateway's properties, so either side may come first. One publishing
 * thread per publisher.
 */
public final class ReplyPublisher implements AutoCloseable {

  private static final AMQP.BasicProperties WIRE =
      new AMQP.BasicProperties.Builder().contentType("application/x-stormslam-wire").build();

  private final String queue;
  private final Duration timeout;
  private final Connection connection;
  private final ConfirmedPublisher publisher;
  /**
   * False from a lost connection until it is recovered and the queue declared again: the
   * connection is open again a moment before the client's own topology recovery declares the
   * queue (which may fail, the broker still starting), and a reply published in between was
   * "not routed" — lost (seen in CI under load).
   */
  private volatile boolean ready = true;

  private ReplyPublisher(String queue, Duration timeout, Connection connection,
      ConfirmedPublisher publisher) {
    this.queue = queue;
    this.timeout = timeout;
    this.connection = connection;
    this.publisher = publisher;
  }

  public static String replyQueue(String session) {
    return "stormslam." + MessageChecks.session(session) + ".replies";
  }

  public static ReplyPublisher open(String amqpUrl, String session, Duration timeout)
      throws TransportException {
    String queue = replyQueue(session);
    ConnectionFactory factory = Amqp.factory(amqpUrl, timeout);
    Connection connection = null;
    try {
      connection = Amqp.connect(factory, "stormslam-replies-" + session);
      Channel channel = connection.createChannel();
      channel.queueDeclare(queue, false, false, false, null);
      ReplyPublisher p = new ReplyPublisher(queue, timeout, connection,
          new ConfirmedPublisher(channel, timeout));
      connection.addShutdownListener(cause -> p.ready = false);
      ((Recoverable) connection).addRecoveryListener(new RecoveryListener() {
        @Override
        public void handleRecovery(Recoverable recovered) {
          try {
            channel.queueDeclare(queue, false, false, false, null);
            p.ready = true;
          } catch (IOException | RuntimeException e) {
            // the broker went again: the next recovery declares it
          }
        }

        @Override
        public void handleRecoveryStarted(Recoverable recovering) {}
      });
      return p;
    } catch (Exception e) {
      if (connection != null) {
        Amqp.close(connection, timeout);
      }
      throw new TransportException("cannot publish replies on " + queue + " at "
          + factory.getHost() + ":" + factory.getPort() + ": " + Amqp.describe(e), e);
    }
  }

  /** Sends one frame; a gateway that is gone (its queue deleted) is a "not routed" error. */
  public void publish(byte[] frame) throws TransportException {
    publisher.publish("", queue, WIRE, frame, "reply on " + queue);
  }

  /**
   * Whether replies can go now: false while the connection reconnects after a broker restart
   * and until the queue is declared again.
   */
  public boolean connected() {
    return ready && connection.isOpen();
  }

  @Override
  public void close() {
    Amqp.close(connection, timeout);
  }
}
