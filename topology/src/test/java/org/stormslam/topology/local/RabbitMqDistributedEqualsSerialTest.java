package org.stormslam.topology.local;

import static org.junit.jupiter.api.Assertions.fail;
import static org.junit.jupiter.api.Assumptions.assumeTrue;

import java.io.IOException;
import java.net.InetSocketAddress;
import java.net.Socket;
import org.junit.jupiter.api.BeforeAll;

/**
 * {@link DistributedEqualsSerial} against a RabbitMQ server on 127.0.0.1:5672 (the default
 * guest account, which RabbitMQ accepts on loopback only). Skipped when none runs — except
 * under {@code CI=true}, where {@code tools/ci-services.sh} must have started one.
 */
class RabbitMqDistributedEqualsSerialTest extends DistributedEqualsSerial {

  private static final String URL = "amqp://guest:guest@127.0.0.1:5672/%2F";

  @BeforeAll
  static void rabbitMqRuns() {
    try (Socket s = new Socket()) {
      s.connect(new InetSocketAddress("127.0.0.1", 5672), 1000);
    } catch (IOException e) {
      if ("true".equals(System.getenv("CI"))) {
        fail("no RabbitMQ on 127.0.0.1:5672 (CI=true: tools/ci-services.sh should start it)");
      }
      assumeTrue(false, "no RabbitMQ on 127.0.0.1:5672");
    }
  }

  @Override
  String brokerUrl() {
    return URL;
  }

  @Override
  String brokerName() {
    return "rabbitmq";
  }
}
