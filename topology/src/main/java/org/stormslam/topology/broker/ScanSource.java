package org.stormslam.topology.broker;

import com.rabbitmq.client.Connection;
import java.time.Duration;
import java.util.concurrent.BlockingQueue;
import org.stormslam.topology.messages.MessageChecks;

/**
 * Consumes a gateway's scan queue {@code stormslam.<session>.scans} (docs/gateway-protocol.md)
 * into a queue the spout polls. The queue is declared with the gateway's properties, so the
 * spout may come first.
 */
public final class ScanSource implements AutoCloseable {

  private static final int PREFETCH = 16;

  private final Connection connection;
  private final Duration timeout;

  private ScanSource(Connection connection, Duration timeout) {
    this.connection = connection;
    this.timeout = timeout;
  }

  public static String scanQueue(String session) {
    return "stormslam." + MessageChecks.session(session) + ".scans";
  }

  public static ScanSource open(String amqpUrl, String queue, Duration timeout,
      BlockingQueue<byte[]> sink) throws TransportException {
    return new ScanSource(
        Amqp.consumer(amqpUrl, "stormslam-scans", queue, false, timeout, sink, PREFETCH), timeout);
  }

  public boolean isOpen() {
    return connection.isOpen();
  }

  @Override
  public void close() {
    if (connection.isOpen()) {
      connection.abort((int) timeout.toMillis());
    }
  }
}
