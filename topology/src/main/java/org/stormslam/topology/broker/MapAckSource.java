package org.stormslam.topology.broker;

import com.rabbitmq.client.Connection;
import java.time.Duration;
import java.util.concurrent.BlockingQueue;
import org.stormslam.topology.messages.MessageChecks;

/**
 * Consumes a gateway's map acknowledgements, queue {@code stormslam.<session>.acks}
 * (docs/gateway-protocol.md), into a queue the map send bolt drains. Only a gateway that
 * assembles maps from changes declares that queue; the cloud never creates it, so a gateway
 * without one simply gets every map whole, and no queue is left behind.
 */
public final class MapAckSource implements AutoCloseable {

  private static final int PREFETCH = 16;

  private final Connection connection;
  private final Duration timeout;

  private MapAckSource(Connection connection, Duration timeout) {
    this.connection = connection;
    this.timeout = timeout;
  }

  public static String ackQueue(String session) {
    return "stormslam." + MessageChecks.session(session) + ".acks";
  }

  /**
   * Consumes the session's acknowledgements into {@code sink}; null when the gateway declared no
   * acknowledgement queue (it takes whole maps only).
   */
  public static MapAckSource open(String amqpUrl, String session, Duration timeout,
      BlockingQueue<byte[]> sink) throws TransportException {
    Connection connection = Amqp.consumer(amqpUrl, "stormslam-acks-" + session, ackQueue(session),
        true, timeout, sink, PREFETCH);
    return connection == null ? null : new MapAckSource(connection, timeout);
  }

  @Override
  public void close() {
    if (connection.isOpen()) {
      connection.abort((int) timeout.toMillis());
    }
  }
}
