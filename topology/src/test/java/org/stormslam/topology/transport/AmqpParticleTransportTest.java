package org.stormslam.topology.transport;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertNotEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;
import static org.stormslam.topology.testing.Sinks.bytes;

import com.rabbitmq.client.Channel;
import com.rabbitmq.client.Connection;
import com.rabbitmq.client.ConnectionFactory;
import java.io.IOException;
import java.time.Duration;
import java.util.ArrayList;
import java.util.List;
import java.util.SplittableRandom;
import java.util.concurrent.BlockingQueue;
import java.util.concurrent.LinkedBlockingQueue;
import java.util.concurrent.TimeUnit;
import org.junit.jupiter.api.AfterAll;
import org.junit.jupiter.api.AfterEach;
import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.TestInfo;
import org.stormslam.topology.broker.EmbeddedBroker;
import org.stormslam.topology.broker.TransportException;
import org.stormslam.topology.testing.Sinks;

class AmqpParticleTransportTest {

  private static final Duration TIMEOUT = Duration.ofSeconds(5);

  private static EmbeddedBroker broker;

  private final List<AutoCloseable> opened = new ArrayList<>();

  @BeforeAll
  static void startBroker() throws Exception {
    broker = EmbeddedBroker.start();
  }

  @AfterAll
  static void stopBroker() {
    broker.close();
  }

  @AfterEach
  void closeAll() throws Exception {
    for (AutoCloseable c : opened) {
      c.close();
    }
  }

  private AmqpParticleTransport open(String session, int tasks) throws TransportException {
    AmqpParticleTransport t = AmqpParticleTransport.open(broker.amqpUrl(), session, tasks, TIMEOUT);
    opened.add(t);
    return t;
  }

  private static String session(TestInfo info) {
    return info.getTestMethod().orElseThrow().getName();
  }

  private static String next(BlockingQueue<byte[]> sink) throws InterruptedException {
    return Sinks.next(sink, TIMEOUT);
  }

  @Test
  void aBroadcastReachesEveryTask(TestInfo info) throws Exception {
    int p = 3;
    AmqpParticleTransport resampler = open(session(info), p);
    List<BlockingQueue<byte[]>> sinks = new ArrayList<>();
    for (int t = 0; t < p; t++) {
      BlockingQueue<byte[]> sink = new LinkedBlockingQueue<>();
      opened.add(open(session(info), p).subscribeAssignments(sink));
      sinks.add(sink);
    }
    resampler.broadcastAssignment(bytes("step 1"));
    resampler.broadcastAssignment(bytes("step 2"));
    for (BlockingQueue<byte[]> sink : sinks) {
      assertEquals("step 1", next(sink));
      assertEquals("step 2", next(sink));
    }
  }

  @Test
  void aDirectMessageReachesOnlyItsTask(TestInfo info) throws Exception {
    int p = 3;
    AmqpParticleTransport sender = open(session(info), p);
    List<BlockingQueue<byte[]>> sinks = new ArrayList<>();
    for (int t = 0; t < p; t++) {
      BlockingQueue<byte[]> sink = new LinkedBlockingQueue<>();
      opened.add(open(session(info), p).subscribeTask(t, sink));
      sinks.add(sink);
    }
    byte[] map = new byte[300_000];
    new SplittableRandom(1).nextBytes(map);
    sender.sendToTask(1, map);
    for (int t = 0; t < p; t++) {
      sender.sendToTask(t, bytes("marker " + t));
    }
    // queues are FIFO: had the map leaked to task 0 or 2, it would come before the marker
    assertArrayEquals(map, sinks.get(1).poll(TIMEOUT.toMillis(), TimeUnit.MILLISECONDS));
    for (int t = 0; t < p; t++) {
      assertEquals("marker " + t, next(sinks.get(t)));
    }
  }

  @Test
  void twoSessionsDoNotMix(TestInfo info) throws Exception {
    String a = session(info) + "-a";
    String b = session(info) + "-b";
    AmqpParticleTransport ta = open(a, 1);
    AmqpParticleTransport tb = open(b, 1);
    BlockingQueue<byte[]> assignA = new LinkedBlockingQueue<>();
    BlockingQueue<byte[]> assignB = new LinkedBlockingQueue<>();
    BlockingQueue<byte[]> taskA = new LinkedBlockingQueue<>();
    BlockingQueue<byte[]> taskB = new LinkedBlockingQueue<>();
    opened.add(ta.subscribeAssignments(assignA));
    opened.add(tb.subscribeAssignments(assignB));
    opened.add(ta.subscribeTask(0, taskA));
    opened.add(tb.subscribeTask(0, taskB));
    ta.broadcastAssignment(bytes("a1"));
    tb.broadcastAssignment(bytes("b1"));
    ta.broadcastAssignment(bytes("a2"));
    tb.broadcastAssignment(bytes("b2"));
    ta.sendToTask(0, bytes("ta1"));
    tb.sendToTask(0, bytes("tb1"));
    ta.sendToTask(0, bytes("ta2"));
    tb.sendToTask(0, bytes("tb2"));
    // each sink sees its own session's two messages back to back: nothing of the other between
    assertEquals(List.of("a1", "a2"), List.of(next(assignA), next(assignA)));
    assertEquals(List.of("b1", "b2"), List.of(next(assignB), next(assignB)));
    assertEquals(List.of("ta1", "ta2"), List.of(next(taskA), next(taskA)));
    assertEquals(List.of("tb1", "tb2"), List.of(next(taskB), next(taskB)));
  }

  @Test
  void aMessageNoQueueTakesIsAnError(TestInfo info) throws Exception {
    AmqpParticleTransport t = open(session(info), 2);
    ConnectionFactory f = new ConnectionFactory();
    f.setUri(broker.amqpUrl());
    try (Connection c = f.newConnection(); Channel ch = c.createChannel()) {
      ch.queueDelete(AmqpParticleTransport.taskQueue(session(info), 1));
    }
    TransportException e = assertThrows(TransportException.class, () -> t.sendToTask(1, bytes("x")));
    assertTrue(e.getMessage().contains("not routed"), e.getMessage());
  }

  @Test
  void leftoversAreDeletedAndWhatIsGoneAlreadyIsNoError(TestInfo info) throws Exception {
    String session = session(info);
    open(session, 2);
    AmqpParticleTransport.deleteLeftovers(broker.amqpUrl(), session, 2, TIMEOUT);
    ConnectionFactory f = new ConnectionFactory();
    f.setUri(broker.amqpUrl());
    try (Connection c = f.newConnection()) {
      for (int t = 0; t < 2; t++) {
        String queue = AmqpParticleTransport.taskQueue(session, t);
        Channel ch = c.createChannel();
        // the broker answers a passive declare of a queue that is not there with a 404
        assertThrows(IOException.class, () -> ch.queueDeclarePassive(queue), queue);
      }
    }
    // the session ended in time and deleted them itself: nothing left, and no error
    AmqpParticleTransport.deleteLeftovers(broker.amqpUrl(), session, 2, TIMEOUT);
  }

  @Test
  void badTaskIdsAndSessionsAreRefused(TestInfo info) throws Exception {
    AmqpParticleTransport t = open(session(info), 2);
    assertThrows(IllegalArgumentException.class, () -> t.sendToTask(2, bytes("x")));
    assertThrows(IllegalArgumentException.class,
        () -> t.subscribeTask(-1, new LinkedBlockingQueue<>()));
    assertThrows(IllegalArgumentException.class,
        () -> AmqpParticleTransport.open(broker.amqpUrl(), "a.b#", 1, TIMEOUT));
  }

  @Test
  void theBrokerWantsItsGeneratedPassword() throws Exception {
    String url = broker.amqpUrl();
    String password = url.substring(url.indexOf(':', 7) + 1, url.indexOf('@'));
    assertTrue(password.length() >= 32, "a generated password");
    String wrong = url.replace(":" + password + "@", ":guest@");
    assertNotEquals(url, wrong);
    TransportException e = assertThrows(TransportException.class,
        () -> AmqpParticleTransport.open(wrong, "s", 1, TIMEOUT));
    assertTrue(!e.getMessage().contains(password), "the error does not leak the password");
  }
}
