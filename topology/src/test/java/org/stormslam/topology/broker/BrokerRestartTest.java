package org.stormslam.topology.broker;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertNotNull;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;
import static org.stormslam.topology.testing.Sinks.bytes;

import com.rabbitmq.client.Channel;
import com.rabbitmq.client.Connection;
import com.rabbitmq.client.ConnectionFactory;
import com.rabbitmq.client.GetResponse;
import java.time.Duration;
import java.util.List;
import java.util.Map;
import java.util.concurrent.BlockingQueue;
import java.util.concurrent.LinkedBlockingQueue;
import java.util.concurrent.TimeUnit;
import org.junit.jupiter.api.AfterAll;
import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.Test;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.wire.PoseReply;
import org.stormslam.core.wire.WireCodec;
import org.stormslam.topology.bolts.BestParticleSendBolt;
import org.stormslam.topology.ids.Components;
import org.stormslam.topology.ids.Streams;
import org.stormslam.topology.settings.TopologySettings;
import org.stormslam.topology.testing.BoltHarness;
import org.stormslam.topology.testing.PrivateRabbitNode;
import org.stormslam.topology.testing.Sinks;
import org.stormslam.topology.testing.TestConfigs;
import org.stormslam.topology.transport.AmqpParticleTransport;

/**
 * A RabbitMQ restart ({@code rabbitmqctl stop_app} / {@code start_app}: connections closed,
 * non-durable queues deleted) costs the topology's connections a pause, not their use: each
 * reconnects within seconds of {@code start_app}, declares its queues again and consumes again.
 */
class BrokerRestartTest {

  private static final Duration TIMEOUT = Duration.ofSeconds(5);
  /** The bound: recovered within 10 s of start_app. */
  private static final long RECOVERY_NANOS = TimeUnit.SECONDS.toNanos(10);

  private static PrivateRabbitNode node;

  @BeforeAll
  static void startNode() throws Exception {
    node = PrivateRabbitNode.start(5674);
  }

  @AfterAll
  static void stopNode() throws Exception {
    if (node != null) {
      node.close();
    }
  }

  private static String next(BlockingQueue<byte[]> sink) throws InterruptedException {
    return Sinks.next(sink, TIMEOUT);
  }

  /** Tries {@code action} until it succeeds, at most 10 s after start_app. */
  private static void within10s(long startedAt, ThrowingRunnable action) throws Exception {
    while (true) {
      try {
        action.run();
        return;
      } catch (TransportException e) {
        if (System.nanoTime() - startedAt > RECOVERY_NANOS) {
          throw new AssertionError("not recovered within 10 s of start_app: " + e.getMessage());
        }
        Thread.sleep(100);
      }
    }
  }

  interface ThrowingRunnable {
    void run() throws Exception;
  }

  @Test
  void theReassignmentTransportReconnectsAndDeclaresItsQueuesAgain() throws Exception {
    String session = "restart-transport";
    long before = BrokerOutages.reconnects();
    try (AmqpParticleTransport resampler =
            AmqpParticleTransport.open(node.amqpUrl(), session, 2, TIMEOUT);
        AmqpParticleTransport task = AmqpParticleTransport.open(node.amqpUrl(), session, 2,
            TIMEOUT)) {
      BlockingQueue<byte[]> direct = new LinkedBlockingQueue<>();
      BlockingQueue<byte[]> broadcast = new LinkedBlockingQueue<>();
      task.subscribeTask(1, direct);
      task.subscribeAssignments(broadcast);
      resampler.sendToTask(1, bytes("before"));
      assertEquals("before", next(direct));

      node.stopApp();
      // while the broker is away a publish fails within its bound instead of waiting
      long t0 = System.nanoTime();
      assertThrows(TransportException.class, () -> resampler.sendToTask(1, bytes("lost")));
      assertTrue(System.nanoTime() - t0 < TIMEOUT.toNanos() + 1_000_000_000L);

      node.startApp();
      long started = System.nanoTime();
      // the task queue is declared again (else: not routed) and consumed again
      within10s(started, () -> resampler.sendToTask(1, bytes("after")));
      assertEquals("after", next(direct));
      // the broadcast subscription's private queue is declared and bound again
      within10s(started, () -> resampler.broadcastAssignment(bytes("assignment")));
      assertEquals("assignment", next(broadcast));
      assertTrue(BrokerOutages.reconnects() >= before + 2, "both connections counted");
      resampler.deleteSession();
    }
  }

  @Test
  void aScanSourceStaysOpenThroughTheRestartAndConsumesAgain() throws Exception {
    String queue = QueueSource.scanQueue("restart-scans");
    BlockingQueue<byte[]> frames = new LinkedBlockingQueue<>();
    try (QueueSource source = QueueSource.scans(node.amqpUrl(), queue, TIMEOUT, frames)) {
      node.stopApp();
      assertTrue(source.isOpen(), "reconnecting counts as open: the spout keeps its session");
      node.startApp();
      long started = System.nanoTime();
      ConnectionFactory f = new ConnectionFactory();
      f.setUri(node.amqpUrl());
      try (Connection c = f.newConnection(); Channel ch = c.createChannel()) {
        // the source declared the scan queue again: a passive declare finds it
        within10s(started, () -> {
          try (Channel probe = c.createChannel()) {
            probe.queueDeclarePassive(queue);
          } catch (Exception e) {
            throw new TransportException("no queue yet", e);
          }
        });
        ch.basicPublish("", queue, null, bytes("scan"));
        assertEquals("scan", next(frames));
        ch.queueDelete(queue);
      }
    }
  }

  @Test
  void aSourceClosedWhileTheBrokerIsAwayDoesNotComeBack() throws Exception {
    String queue = QueueSource.scanQueue("restart-closed");
    QueueSource source = QueueSource.scans(node.amqpUrl(), queue, TIMEOUT,
        new LinkedBlockingQueue<>());
    node.stopApp();
    source.close(); // the spout gave the session up meanwhile
    node.startApp();
    Thread.sleep(3 * Amqp.RECONNECT_DELAYS_MS.get(Amqp.RECONNECT_DELAYS_MS.size() - 1));
    ConnectionFactory f = new ConnectionFactory();
    f.setUri(node.amqpUrl());
    try (Connection c = f.newConnection(); Channel ch = c.createChannel()) {
      // nobody declared the queue again, so nobody consumes it: declaring it finds no consumer
      assertEquals(0, ch.queueDeclare(queue, false, false, false, null).getConsumerCount(),
          "a closed source stays closed: it would take scans nobody reads");
      ch.queueDelete(queue);
    }
  }

  @Test
  void aReplyWaitsForTheBrokerInsteadOfBeingDropped() throws Exception {
    String session = "restart-replies";
    String queue = ReplyPublisher.replyQueue(session);
    BestParticleSendBolt bolt = new BestParticleSendBolt();
    TopologySettings settings = new TopologySettings(node.amqpUrl(), null, session, 1,
        TestConfigs.acesExcerpt(), TIMEOUT);
    BoltHarness h = BoltHarness.prepare(bolt, Components.BEST_PARTICLE_SEND, 0, settings,
        Map.of());
    ConnectionFactory f = new ConnectionFactory();
    f.setUri(node.amqpUrl());
    try {
      try (Connection c = f.newConnection(); Channel ch = c.createChannel()) {
        ch.queueDeclare(queue, false, false, false, null);
        bolt.execute(h.tuple(Components.DISPATCHER, 0, Streams.POSES, reply(session, 1)));
        assertNotNull(get(ch, queue));
      }
      node.stopApp();
      Thread restart = new Thread(() -> {
        try {
          Thread.sleep(2000);
          node.startApp();
        } catch (Exception e) {
          throw new IllegalStateException(e);
        }
      });
      restart.start();
      // published while the broker is away: waits, then goes to the queue declared again
      bolt.execute(h.tuple(Components.DISPATCHER, 0, Streams.POSES, reply(session, 2)));
      restart.join();
      try (Connection c = f.newConnection(); Channel ch = c.createChannel()) {
        GetResponse got = get(ch, queue);
        assertNotNull(got, "the reply sent during the outage arrived");
        assertEquals(2, ((PoseReply) WireCodec.decode(got.getBody())).sequence());
        ch.queueDelete(queue);
      }
      assertTrue(h.collector.errors.isEmpty());
    } finally {
      bolt.cleanup();
    }
  }

  private static PoseReply reply(String session, long sequence) {
    return new PoseReply(session, 0, sequence, new Pose2D(1, 2, 0.25), new double[9], List.of());
  }

  private static GetResponse get(Channel ch, String queue) throws Exception {
    for (int k = 0; k < 50; k++) {
      GetResponse got = ch.basicGet(queue, true);
      if (got != null) {
        return got;
      }
      Thread.sleep(100);
    }
    return null;
  }
}
