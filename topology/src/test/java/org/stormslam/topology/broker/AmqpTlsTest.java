package org.stormslam.topology.broker;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertInstanceOf;
import static org.junit.jupiter.api.Assertions.assertNotNull;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;
import static org.junit.jupiter.api.Assumptions.assumeTrue;

import com.rabbitmq.client.Channel;
import com.rabbitmq.client.Connection;
import com.rabbitmq.client.GetResponse;
import java.io.IOException;
import java.net.InetAddress;
import java.nio.charset.StandardCharsets;
import java.time.Duration;
import javax.net.ssl.SSLException;
import org.junit.jupiter.api.AfterAll;
import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.Test;
import org.stormslam.topology.testing.PrivateRabbitNode;

/**
 * {@code amqps://} against a RabbitMQ node that speaks only TLS, its certificate signed by a CA
 * made as the node started: the CA the URL names is trusted, any other is refused with a clear
 * error — also when the URL names none (the JVM's trust store decides, never "trust anything"),
 * and when the host is not the one the certificate names.
 */
class AmqpTlsTest {

  private static final Duration TIMEOUT = Duration.ofSeconds(10);
  private static PrivateRabbitNode node;

  @BeforeAll
  static void startNode() throws Exception {
    node = PrivateRabbitNode.startTls(5676);
  }

  @AfterAll
  static void stopNode() throws Exception {
    if (node != null) {
      node.close();
    }
  }

  private static Connection connect(String url) throws Exception {
    return Amqp.connect(Amqp.factory(url, TIMEOUT), "amqp-tls-test");
  }

  @Test
  void aCertificateSignedByTheNamedCaCarriesMessages() throws Exception {
    Connection connection = connect(node.amqpsUrl(node.caFile()));
    try {
      Channel channel = connection.createChannel();
      String queue = channel.queueDeclare().getQueue();
      byte[] body = "over TLS".getBytes(StandardCharsets.UTF_8);
      channel.basicPublish("", queue, null, body);
      GetResponse got = null;
      for (int i = 0; i < 50 && got == null; i++) {
        got = channel.basicGet(queue, true);
        Thread.sleep(got == null ? 100 : 0);
      }
      assertNotNull(got, "the message came back");
      assertArrayEquals(body, got.getBody());
    } finally {
      Amqp.close(connection, TIMEOUT);
    }
  }

  @Test
  void aCertificateFromAnotherCaIsRefused() {
    IOException e = assertThrows(IOException.class,
        () -> connect(node.amqpsUrl(node.otherCaFile())));
    assertTrue(e.getMessage().startsWith("TLS to the broker at 127.0.0.1:5676 failed"),
        e.getMessage());
    assertInstanceOf(SSLException.class, e.getCause());
  }

  @Test
  void withoutACaFileTheJvmTrustStoreDecides() {
    String url = node.amqpsUrl(node.caFile());
    IOException e = assertThrows(IOException.class,
        () -> connect(url.substring(0, url.indexOf('?'))));
    assertInstanceOf(SSLException.class, e.getCause(), "a test CA is in no trust store");
  }

  @Test
  void aHostTheCertificateDoesNotNameIsRefused() throws Exception {
    assumeTrue(InetAddress.getByName("localhost").isLoopbackAddress()
        && InetAddress.getByName("localhost").getAddress().length == 4, "localhost is 127.0.0.1");
    String url = node.amqpsUrl(node.caFile()).replace("@127.0.0.1:", "@localhost:");
    IOException e = assertThrows(IOException.class, () -> connect(url));
    assertInstanceOf(SSLException.class, e.getCause(), "the certificate names 127.0.0.1 only");
  }

  @Test
  void aCaFileIsForTlsOnlyAndTheOnlyQueryParameter() {
    IllegalArgumentException plain = assertThrows(IllegalArgumentException.class,
        () -> Amqp.factory("amqp://guest:guest@127.0.0.1:5672/%2F?cacertfile=/ca.pem", TIMEOUT));
    assertEquals("a cacertfile is for an amqps:// URL (TLS), not amqp://", plain.getMessage());
    IllegalArgumentException other = assertThrows(IllegalArgumentException.class,
        () -> Amqp.factory("amqps://u:secret@127.0.0.1:5671/%2F?verify=verify_none", TIMEOUT));
    assertEquals("the AMQP URL's query may only name a cacertfile=FILE, not verify",
        other.getMessage());
    IllegalArgumentException missing = assertThrows(IllegalArgumentException.class,
        () -> Amqp.factory("amqps://u:secret@127.0.0.1:5671/%2F?cacertfile=/no/such.pem",
            TIMEOUT));
    assertTrue(missing.getMessage().startsWith("cannot use the broker's CA file /no/such.pem"),
        missing.getMessage());
    assertTrue(!missing.getMessage().contains("secret"));
  }
}
