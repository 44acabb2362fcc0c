package org.stormslam.topology.broker;

import com.rabbitmq.client.AMQP;
import com.rabbitmq.client.Channel;
import com.rabbitmq.client.Connection;
import com.rabbitmq.client.ConnectionFactory;
import com.rabbitmq.client.DeliverCallback;
import com.rabbitmq.client.RecoveryDelayHandler;
import com.rabbitmq.client.ShutdownSignalException;
import com.rabbitmq.client.impl.DefaultExceptionHandler;
import java.io.IOException;
import java.time.Duration;
import java.util.List;
import java.util.concurrent.BlockingQueue;
import java.util.concurrent.TimeUnit;
import java.util.concurrent.TimeoutException;
import javax.net.ssl.SSLException;

/**
 * How every stormslam AMQP connection is made: every call bounded by one timeout; a connection
 * the broker closed reconnects with bounded backoff ({@link BrokerOutages} logs and counts it).
 */
public final class Amqp {

  /**
   * Waits between reconnection attempts, the last repeated: a broker back after a restart is
   * found within 2 s, and a broker that stays away costs one attempt every 2 s.
   */
  static final List<Long> RECONNECT_DELAYS_MS = List.of(250L, 500L, 1000L, 2000L);

  private Amqp() {}

  /**
   * A factory for {@code amqpUrl} where connecting, the handshake, channel calls and shutdown
   * are all bounded by {@code timeout}, the heartbeat is the timeout too (a lost broker is an
   * error within it). A connection the broker closed or lost reconnects on its own, waiting
   * {@link #RECONNECT_DELAYS_MS} between attempts, and declares again the exchanges, queues,
   * bindings and consumers it had declared (a restarted broker has lost every non-durable one);
   * meanwhile its calls fail at once, so a caller's step or publish fails within its own bound
   * instead of waiting for the broker. Open connections with {@link #connect}, which has them
   * reported to {@link BrokerOutages}. An {@code amqps://} URL is TLS with the broker's
   * certificate verified ({@link BrokerTls}: {@code ?cacertfile=CA.pem}, else the JVM's trust
   * store).
   */
  public static ConnectionFactory factory(String amqpUrl, Duration timeout) {
    int millis = Math.toIntExact(timeout.toMillis());
    ConnectionFactory factory = new ConnectionFactory();
    BrokerTls.setUri(factory, amqpUrl);
    factory.setConnectionTimeout(millis);
    factory.setHandshakeTimeout(millis);
    factory.setChannelRpcTimeout(millis);
    factory.setShutdownTimeout(millis);
    factory.setRequestedHeartbeat(Math.max(1, millis / 1000));
    factory.setAutomaticRecoveryEnabled(true);
    factory.setTopologyRecoveryEnabled(true);
    factory.setRecoveryDelayHandler(
        new RecoveryDelayHandler.ExponentialBackoffDelayHandler(RECONNECT_DELAYS_MS));
    factory.setExceptionHandler(new DefaultExceptionHandler() {
      @Override
      public void handleUnexpectedConnectionDriverException(Connection conn, Throwable e) {
        // a broker that went away: BrokerOutages says so once for all connections
      }
    });
    return factory;
  }

  /** A new connection named {@code name} whose outages {@link BrokerOutages} logs and counts. */
  public static Connection connect(ConnectionFactory factory, String name)
      throws IOException, TimeoutException {
    Connection connection;
    try {
      connection = factory.newConnection(name);
    } catch (SSLException e) {
      throw new IOException("TLS to the broker at " + factory.getHost() + ":" + factory.getPort()
          + " failed (is its certificate signed by the CA the URL's " + BrokerTls.CA_PARAMETER
          + " names, for that host?): " + describe(e), e);
    }
    BrokerOutages.watch(connection, name);
    return connection;
  }

  /**
   * Closes {@code connection} at once, within the timeout, also while it is reconnecting (which
   * then stops).
   */
  public static void close(Connection connection, Duration timeout) {
    connection.abort(Math.toIntExact(timeout.toMillis()));
    BrokerOutages.closed(connection);
  }

  public static String describe(Exception e) {
    String m = e.getMessage();
    if (m == null && e.getCause() != null) {
      m = e.getCause().toString();
    }
    return e.getClass().getSimpleName() + (m == null ? "" : ": " + m);
  }

  /** A delete on a channel of its own. */
  @FunctionalInterface
  public interface Delete {
    void on(Channel channel) throws IOException;
  }

  /**
   * Runs {@code delete} on a channel of its own on {@code connection}: a "not found" (404, which
   * closes the channel) means what it deletes is gone already, and is no error.
   */
  public static void deleteIfThere(Connection connection, Delete delete)
      throws IOException, TimeoutException {
    Channel channel = connection.createChannel();
    try {
      delete.on(channel);
    } catch (IOException e) {
      if (!(e.getCause() instanceof ShutdownSignalException s
          && s.getReason() instanceof AMQP.Channel.Close close
          && close.getReplyCode() == AMQP.NOT_FOUND)) {
        throw e;
      }
    } finally {
      if (channel.isOpen()) {
        channel.close();
      }
    }
  }

  /** A connection of its own and the channel consuming on it. */
  record Consumer(Connection connection, Channel channel) {}

  /**
   * A connection of its own consuming {@code queue} into {@code sink} ({@link #consume}), the queue declared
   * with the gateway's properties, or, when {@code onlyIfDeclared}, used only if someone declared
   * it already: then null when it does not exist. Every failure is a {@link TransportException}.
   */
  static Consumer consumer(String amqpUrl, String connectionName, String queue,
      boolean onlyIfDeclared, Duration timeout, BlockingQueue<byte[]> sink, int prefetch)
      throws TransportException {
    ConnectionFactory factory = factory(amqpUrl, timeout);
    Connection connection = null;
    try {
      connection = connect(factory, connectionName);
      Channel channel = connection.createChannel();
      if (onlyIfDeclared) {
        try {
          channel.queueDeclarePassive(queue);
        } catch (IOException absent) {
          // the broker closed the channel (404): nobody declared the queue
          close(connection, timeout);
          return null;
        }
      } else {
        channel.queueDeclare(queue, false, false, false, null);
      }
      consume(channel, queue, sink, timeout, prefetch);
      return new Consumer(connection, channel);
    } catch (Exception e) {
      if (connection != null) {
        close(connection, timeout);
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
      try {
        if (taken) {
          channel.basicAck(deliveryTag, false);
        } else {
          channel.basicNack(deliveryTag, false, true);
        }
      } catch (IOException | ShutdownSignalException e) {
        // the broker went: an unacknowledged message is redelivered (or went with the queue),
        // and the connection reconnects by itself
      }
    };
    channel.basicConsume(queue, false, deliver, tag -> { });
    return new Subscription(channel, queue);
  }
}
