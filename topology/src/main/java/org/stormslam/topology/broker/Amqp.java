package org.stormslam.topology.broker;

import com.rabbitmq.client.Channel;
import com.rabbitmq.client.Connection;
import com.rabbitmq.client.ConnectionFactory;
import com.rabbitmq.client.DeliverCallback;
import java.io.IOException;
import java.time.Duration;
import java.util.concurrent.BlockingQueue;
import java.util.concurrent.TimeUnit;

/** How every stormslam AMQP connection is made: bounded by one timeout, no silent recovery. */
public final class Amqp {

  private Amqp() {}

  /**
   * A factory for {@code amqpUrl} where connecting, the handshake, channel calls and shutdown
   * are all bounded by {@code timeout}, the heartbeat is the timeout too (a lost broker is an
   * error within it) and automatic recovery is off (it would hide the loss).
   */
  public static ConnectionFactory factory(String amqpUrl, Duration timeout) {
    int millis = Math.toIntExact(timeout.toMillis());
    ConnectionFactory factory = new ConnectionFactory();
    try {
      factory.setUri(amqpUrl);
    } catch (Exception e) {
      // the URL holds the password: never put it into the message
      throw new IllegalArgumentException("not an AMQP URL", e);
    }
    factory.setConnectionTimeout(millis);
    factory.setHandshakeTimeout(millis);
    factory.setChannelRpcTimeout(millis);
    factory.setShutdownTimeout(millis);
    factory.setRequestedHeartbeat(Math.max(1, millis / 1000));
    factory.setAutomaticRecoveryEnabled(false);
    factory.setTopologyRecoveryEnabled(false);
    return factory;
  }

  public static String describe(Exception e) {
    String m = e.getMessage();
    if (m == null && e.getCause() != null) {
      m = e.getCause().toString();
    }
    return e.getClass().getSimpleName() + (m == null ? "" : ": " + m);
  }

  /**
   * A connection consuming {@code queue} into {@code sink} ({@link #consume}), the queue declared
   * with the gateway's properties, or, when {@code onlyIfDeclared}, used only if someone declared
   * it already: then null when it does not exist. Every failure is a {@link TransportException}.
   */
  static Connection consumer(String amqpUrl, String connectionName, String queue,
      boolean onlyIfDeclared, Duration timeout, BlockingQueue<byte[]> sink, int prefetch)
      throws TransportException {
    ConnectionFactory factory = factory(amqpUrl, timeout);
    Connection connection = null;
    try {
      connection = factory.newConnection(connectionName);
      Channel channel = connection.createChannel();
      if (onlyIfDeclared) {
        try {
          channel.queueDeclarePassive(queue);
        } catch (IOException absent) {
          // the broker closed the channel (404): nobody declared the queue
          connection.abort((int) timeout.toMillis());
          return null;
        }
      } else {
        channel.queueDeclare(queue, false, false, false, null);
      }
      consume(channel, queue, sink, timeout, prefetch);
      return connection;
    } catch (Exception e) {
      if (connection != null) {
        connection.abort((int) timeout.toMillis());
      }
      throw new TransportException("cannot consume " + queue + " at " + factory.getHost() + ":"
          + factory.getPort() + ": " + describe(e), e);
    }
  }

  /**
   * Consumes {@code queue} into {@code sink}: the broker's thread only hands the bytes over. A
   * message is acknowledged once the sink took it; a sink still full after the timeout gets it
   * back later (requeued), so nothing is lost and the broker thread is never blocked forever.
   */
  public static Subscription consume(Channel channel, String queue, BlockingQueue<byte[]> sink,
      Duration timeout, int prefetch) throws IOException {
    channel.basicQos(prefetch);
    DeliverCallback deliver = (tag, delivery) -> {
      long deliveryTag = delivery.getEnvelope().getDeliveryTag();
      boolean taken;
      try {
        taken = sink.offer(delivery.getBody(), timeout.toMillis(), TimeUnit.MILLISECONDS);
      } catch (InterruptedException e) {
        Thread.currentThread().interrupt();
        taken = false;
      }
      if (taken) {
        channel.basicAck(deliveryTag, false);
      } else {
        channel.basicNack(deliveryTag, false, true);
      }
    };
    channel.basicConsume(queue, false, deliver, tag -> { });
    return new Subscription(channel, queue);
  }
}
