package org.stormslam.topology.broker;

import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTimeoutPreemptively;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.time.Duration;
import java.util.concurrent.LinkedBlockingQueue;
import org.junit.jupiter.api.Test;
import org.stormslam.topology.transport.AmqpParticleTransport;

/** A broker that goes away gives a clear error within the timeout, never a hang. */
class BrokerLossTest {

  private static final Duration TIMEOUT = Duration.ofSeconds(2);

  @Test
  void aClosedBrokerIsReportedWithinTheTimeout() throws Exception {
    EmbeddedBroker broker = EmbeddedBroker.start();
    String url = broker.amqpUrl();
    try (AmqpParticleTransport t = AmqpParticleTransport.open(url, "lost", 2, TIMEOUT)) {
      t.subscribeTask(0, new LinkedBlockingQueue<>());
      t.sendToTask(0, new byte[] {1});
      broker.close();
      assertTimeoutPreemptively(Duration.ofSeconds(10), () -> {
        TransportException e =
            assertThrows(TransportException.class, () -> t.broadcastAssignment(new byte[] {2}));
        assertTrue(e.getMessage().contains("session lost"), e.getMessage());
        TransportException reopen = assertThrows(TransportException.class,
            () -> AmqpParticleTransport.open(url, "lost", 2, TIMEOUT));
        assertTrue(reopen.getMessage().contains("cannot open"), reopen.getMessage());
      });
    }
  }
}
