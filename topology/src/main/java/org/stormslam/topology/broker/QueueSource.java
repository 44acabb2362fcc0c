package org.stormslam.topology.broker;

import com.rabbitmq.client.Channel;
import com.rabbitmq.client.Connection;
import java.time.Duration;
import java.util.concurrent.BlockingQueue;
import org.stormslam.topology.messages.MessageChecks;

/**
 * Consumes one of a gateway's queues (docs/gateway-protocol.md) into a queue that a spout or
 * bolt drains: its scans, {@code stormslam.<session>.scans} ({@link #scans}), or its map
 * acknowledgements, {@code stormslam.<session>.acks} ({@link #acks}).
 */
public final class QueueSource implements AutoCloseable {

  private static final int PREFETCH = 16;

  private final Channel channel;
  private final Connection connection;
  private final Duration timeout;
  private volatile boolean closed;

  private QueueSource(Amqp.Consumer consumer, Duration timeout) {
    this.channel = consumer.channel();
    this.connection = consumer.connection();
    this.timeout = timeout;
  }

  public static String scanQueue(String session) {
    return "stormslam." + MessageChecks.session(session) + ".scans";
  }

  public static String ackQueue(String session) {
    return "stormslam." + MessageChecks.session(session) + ".acks";
  }

  /**
   * The scans of {@code queue}. The queue is declared with the gateway's properties, so the
   * spout may come first.
   */
  public static QueueSource scans(String amqpUrl, String queue, Duration timeout,
      BlockingQueue<byte[]> sink) throws TransportException {
    return new QueueSource(
        Amqp.consumer(amqpUrl, "stormslam-scans", queue, false, timeout, sink, PREFETCH), timeout);
  }

  /**
   * The session's map acknowledgements; null when the gateway declared no acknowledgement queue
   * (it takes whole maps only). The cloud never creates that queue, so none is left behind.
   */
  public static QueueSource acks(String amqpUrl, String session, Duration timeout,
      BlockingQueue<byte[]> sink) throws TransportException {
    Amqp.Consumer s = Amqp.consumer(amqpUrl, "stormslam-acks-" + session, ackQueue(session),
        true, timeout, sink, PREFETCH);
    return s == null ? null : new QueueSource(s, timeout);
  }

  /**
   * Open, or reconnecting after the broker closed it (it then consumes again by itself); not
   * when the broker closed its channel (after a restart, a queue nobody declared again).
   */
  public boolean isOpen() {
    return !closed && (channel.isOpen() || BrokerOutages.recovering(connection));
  }

  @Override
  public void close() {
    closed = true;
    Amqp.close(connection, timeout);
  }
}
