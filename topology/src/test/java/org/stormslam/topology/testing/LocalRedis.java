package org.stormslam.topology.testing;

import static org.junit.jupiter.api.Assertions.fail;
import static org.junit.jupiter.api.Assumptions.assumeTrue;

import java.io.IOException;
import java.net.InetAddress;
import java.net.InetSocketAddress;
import java.net.ServerSocket;
import java.net.Socket;
import redis.clients.jedis.RedisClient;

/**
 * The Redis server of the tests: 127.0.0.1:${REDIS_PORT:-6379}, as {@code tools/ci-services.sh}
 * starts it. A test that needs it calls {@link #url()} first: without a server it is skipped
 * with the reason — except under {@code CI=true}, where it fails.
 */
public final class LocalRedis {

  public static final int PORT = Integer.parseInt(System.getenv().getOrDefault("REDIS_PORT",
      "6379"));

  private LocalRedis() {}

  /** The server's URL (database 0), once it accepts a connection. */
  public static String url() {
    try (Socket s = new Socket()) {
      s.connect(new InetSocketAddress("127.0.0.1", PORT), 1000);
    } catch (IOException e) {
      if ("true".equals(System.getenv("CI"))) {
        fail("no Redis on 127.0.0.1:" + PORT + " (CI=true: tools/ci-services.sh should start it)");
      }
      assumeTrue(false, "no Redis on 127.0.0.1:" + PORT);
    }
    return "redis://127.0.0.1:" + PORT + "/0";
  }

  /** Removes the checkpoints of every session whose id starts with {@code prefix}. */
  public static void deleteSessions(String prefix) {
    try (RedisClient redis = RedisClient.create("127.0.0.1", PORT)) {
      for (String key : redis.keys("stormslam:{" + prefix + "*")) {
        redis.del(key);
      }
    }
  }

  /** A loopback port where nothing listens (it was free a moment ago). */
  public static int deadPort() throws IOException {
    try (ServerSocket s = new ServerSocket(0, 1, InetAddress.getLoopbackAddress())) {
      return s.getLocalPort();
    }
  }
}
