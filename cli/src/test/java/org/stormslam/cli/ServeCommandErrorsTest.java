package org.stormslam.cli;

import static org.junit.jupiter.api.Assertions.assertEquals;

import org.junit.jupiter.api.Test;
import org.stormslam.cli.Console.Outcome;
import org.stormslam.cli.local.LocalServeCommand;

/**
 * {@code stormslam serve} needs running servers the gateways can reach; without them, or with a
 * bad option, it stops before starting anything: exit 2 and one line saying what is missing.
 * (Serving itself: src/test/e2e/test_serve.py.)
 */
class ServeCommandErrorsTest {

  private static Outcome serve(String... args) {
    return Console.capture(() -> CommandLines.execute(new LocalServeCommand(), args));
  }

  @Test
  void withoutABrokerItSaysWhyTheEmbeddedOneWillNotDo() {
    Outcome r = serve("--zk", "127.0.0.1:2181", "--broker", "");
    assertEquals(2, r.code(), r.err());
    assertEquals("stormslam: serve needs a running broker: --broker URL or STORMSLAM_BROKER_URL"
        + " (an embedded one's password would not reach the gateways)", r.err().strip());
  }

  @Test
  void withoutZooKeeperItAsksForOne() {
    Outcome r = serve("--broker", "amqp://127.0.0.1:5672/%2F");
    assertEquals(2, r.code(), r.err());
    assertEquals("stormslam: serve needs a running ZooKeeper, where the gateways register:"
        + " --zk CONNECT", r.err().strip());
  }

  @Test
  void aNegativeDurationIsRefused() {
    Outcome r = serve("--broker", "amqp://127.0.0.1:5672/%2F", "--zk", "127.0.0.1:2181",
        "--for", "-1");
    assertEquals(2, r.code(), r.err());
    assertEquals("stormslam: --for -1: expected 0 or more seconds", r.err().strip());
  }
}
