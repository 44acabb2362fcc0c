package org.stormslam.topology.testing;

import static org.junit.jupiter.api.Assertions.fail;
import static org.junit.jupiter.api.Assumptions.assumeTrue;

import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.concurrent.TimeUnit;

/**
 * A RabbitMQ node of this test's own ({@code tools/faults/rabbit-node.sh}: its own node name,
 * port and data), which a test may stop and start as an operator would — never the shared
 * server on 5672. Without {@code rabbitmq-server} the test is skipped, except under
 * {@code CI=true}, where that is a failure.
 */
public final class PrivateRabbitNode implements AutoCloseable {

  private static final Path SCRIPT = Path.of("..", "tools", "faults", "rabbit-node.sh");

  private final int port;

  private PrivateRabbitNode(int port) {
    this.port = port;
  }

  /** Starts (or reuses) the node on 127.0.0.1:{@code port}. */
  public static PrivateRabbitNode start(int port) throws Exception {
    return start(port, "start");
  }

  /**
   * Starts (or reuses) a node speaking only AMQP over TLS on 127.0.0.1:{@code port}, its
   * certificate signed by {@link #caFile} (made by the script as it starts the node).
   */
  public static PrivateRabbitNode startTls(int port) throws Exception {
    return start(port, "start-tls");
  }

  private static PrivateRabbitNode start(int port, String command) throws Exception {
    PrivateRabbitNode node = new PrivateRabbitNode(port);
    int rc = node.run(command);
    if (rc != 0) {
      String why = "no private RabbitMQ node on port " + port + " (rabbit-node.sh " + command
          + ": exit " + rc + ")";
      if ("true".equals(System.getenv("CI"))) {
        fail(why + "; CI=true: tools/ci-services.sh installs rabbitmq-server");
      }
      assumeTrue(false, why);
    }
    return node;
  }

  public String amqpUrl() {
    return "amqp://guest:guest@127.0.0.1:" + port + "/%2F";
  }

  /** The URL of a {@link #startTls} node, trusting the certificates {@code ca} signed. */
  public String amqpsUrl(Path ca) {
    return "amqps://guest:guest@127.0.0.1:" + port + "/%2F?cacertfile=" + ca;
  }

  /** The CA that signed a {@link #startTls} node's certificate. */
  public Path caFile() {
    return tlsDirectory().resolve("ca.pem");
  }

  /** A CA that signed nothing of the node's. */
  public Path otherCaFile() {
    return tlsDirectory().resolve("other-ca.pem");
  }

  private Path tlsDirectory() {
    return Path.of("/tmp", "stormslam-rabbit-" + port, "tls");
  }

  /** {@code rabbitmqctl stop_app}: every connection closed, every non-durable queue gone. */
  public void stopApp() throws Exception {
    check("stop-app");
  }

  public void startApp() throws Exception {
    check("start-app");
  }

  private void check(String command) throws Exception {
    int rc = run(command);
    if (rc != 0) {
      throw new IllegalStateException("rabbit-node.sh " + command + ": exit " + rc);
    }
  }

  private int run(String command) throws IOException, InterruptedException {
    if (!Files.isExecutable(SCRIPT)) {
      throw new IllegalStateException(SCRIPT.toAbsolutePath() + " is missing");
    }
    Process p = new ProcessBuilder(SCRIPT.toString(), command, Integer.toString(port))
        .redirectErrorStream(true).redirectOutput(ProcessBuilder.Redirect.DISCARD).start();
    if (!p.waitFor(90, TimeUnit.SECONDS)) {
      p.destroyForcibly();
      return -1;
    }
    return p.exitValue();
  }

  @Override
  public void close() throws Exception {
    run("stop");
  }
}
