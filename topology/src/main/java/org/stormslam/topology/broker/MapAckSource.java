package org.stormslam.topology.broker;

import com.rabbitmq.client.Channel;
import com.rabbitmq.client.Connection;
import com.rabbitmq.client.ConnectionFactory;
import java.io.IOException;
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
    String queue = ackQueue(session);
    ConnectionFactory factory = Amqp.factory(amqpUrl, timeout);
    Connection connection = null;
    try {
      connection = factory.newConnection("stormslam-acks-" + session);
      Channel probe = connection.createChannel();
      try {
        probe.queueDeclarePassive(queue);
      } catch (IOException absent) {
        // the broker closed the probe's channel (404): this gateway does not acknowledge maps
        connection.abort((int) timeout.toMillis());
        return null;
      }
      Amqp.consume(probe, queue, sink, timeout, PREFETCH);
      return new MapAckSource(connection, timeout);
    } catch (Exception e) {
      if (connection != null) {
        connection.abort((int) timeout.toMillis());
      }
      throw new TransportException("cannot consume " + queue + " at " + factory.getHost() + ":"
          + factory.getPort() + ": " + Amqp.describe(e), e);
    }
  }

  @Override
  public void close() {
    if (connection.isOpen()) {
      connection.abort((int) timeout.toMillis());
    }
  }
}
