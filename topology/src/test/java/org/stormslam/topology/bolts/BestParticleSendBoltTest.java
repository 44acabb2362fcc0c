package org.stormslam.topology.bolts;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertNotNull;
import static org.junit.jupiter.api.Assertions.assertTrue;

import com.rabbitmq.client.Channel;
import com.rabbitmq.client.Connection;
import com.rabbitmq.client.ConnectionFactory;
import com.rabbitmq.client.GetResponse;
import java.time.Duration;
import java.util.List;
import java.util.Map;
import org.junit.jupiter.api.AfterAll;
import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.Test;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.wire.PoseReply;
import org.stormslam.core.wire.WireCodec;
import org.stormslam.topology.broker.EmbeddedBroker;
import org.stormslam.topology.broker.ReplyPublisher;
import org.stormslam.topology.ids.Components;
import org.stormslam.topology.ids.Streams;
import org.stormslam.topology.settings.TopologySettings;
import org.stormslam.topology.testing.BoltHarness;

/** The send bolts publish on the session's reply queue of a real (embedded) broker. */
class BestParticleSendBoltTest {

  private static EmbeddedBroker broker;

  @BeforeAll
  static void startBroker() throws Exception {
    broker = EmbeddedBroker.start();
  }

  @AfterAll
  static void stopBroker() {
    broker.close();
  }

  @Test
  void aPoseReplyGoesToItsSessionsReplyQueueInTheWireFormat() throws Exception {
    String session = "send-test";
    BestParticleSendBolt bolt = new BestParticleSendBolt();
    TopologySettings settings = new TopologySettings(broker.amqpUrl(), null, session, 1,
        BoltTests.config(), Duration.ofSeconds(5));
    BoltHarness h = BoltHarness.prepare(bolt, Components.BEST_PARTICLE_SEND, 0, settings,
        Map.of());
    ConnectionFactory f = new ConnectionFactory();
    f.setUri(broker.amqpUrl());
    try (Connection c = f.newConnection(); Channel ch = c.createChannel()) {
      // the gateway declares its reply queue before it sends
      ch.queueDeclare(ReplyPublisher.replyQueue(session), false, false, false, null);
      PoseReply reply = new PoseReply(session, 3, 17, new Pose2D(1, 2, 0.25), new double[9],
          List.of());
      bolt.execute(h.tuple(Components.DISPATCHER, 0, Streams.POSES, reply));
      GetResponse got = null;
      for (int k = 0; k < 50 && got == null; k++) {
        got = ch.basicGet(ReplyPublisher.replyQueue(session), true);
        if (got == null) {
          Thread.sleep(100);
        }
      }
      assertNotNull(got, "the reply arrived");
      PoseReply decoded = (PoseReply) WireCodec.decode(got.getBody());
      assertEquals(reply.pose(), decoded.pose());
      assertEquals(17, decoded.sequence());
      // a reply for a session whose gateway is gone (no queue) is counted, not thrown
      bolt.execute(h.tuple(Components.DISPATCHER, 0, Streams.POSES,
          new PoseReply("gone-session", 0, 0, Pose2D.ZERO, new double[9], List.of())));
      assertTrue(h.collector.errors.isEmpty());
    } finally {
      bolt.cleanup();
    }
  }
}
