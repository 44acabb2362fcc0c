package org.stormslam.topology.checkpoint;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.time.Duration;
import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.Test;
import org.stormslam.topology.testing.LocalRedis;
import redis.clients.jedis.RedisClient;

/**
 * The Redis store keeps the contract against a real redis-server (127.0.0.1, {@link
 * LocalRedis}); its sessions expire; a server that does not answer is a one-line
 * {@link CheckpointException} naming host:port, never the password.
 */
class RedisCheckpointStoreTest extends CheckpointStoreContract {

  private static final Duration TIMEOUT = Duration.ofSeconds(5);
  private static String url;

  @BeforeAll
  static void redisRuns() {
    url = LocalRedis.url();
  }

  @Override
  CheckpointStore store() {
    return RedisCheckpointStore.of(url, TIMEOUT);
  }

  @Test
  void aSessionExpiresADayAfterItsLastWrite() {
    String s = newSession();
    store().put(s, "patch.1", bytes(10, 1));
    try (RedisClient redis = RedisClient.create("127.0.0.1", LocalRedis.PORT)) {
      for (String key : new String[] {"parts", "bytes"}) {
        long ttl = redis.pttl("stormslam:{" + s + "}:" + key);
        assertTrue(ttl > RedisCheckpointStore.SESSION_TTL.toMillis() - 60_000
            && ttl <= RedisCheckpointStore.SESSION_TTL.toMillis(), key + " expires in " + ttl);
      }
    }
  }

  @Test
  void aServerThatDoesNotAnswerIsAnErrorNamingHostAndPortNotThePassword() throws Exception {
    int port = LocalRedis.deadPort();
    CheckpointStore dead = RedisCheckpointStore.of(
        "redis://:s3cret-pw@127.0.0.1:" + port + "/0", Duration.ofSeconds(1));
    for (Runnable call : new Runnable[] {
        () -> dead.put("s", "patch.1", new byte[1]), () -> dead.get("s", "patch.1"),
        () -> dead.keys("s"), () -> dead.bytes("s"), () -> dead.deleteSession("s")}) {
      CheckpointException e = assertThrows(CheckpointException.class, call::run);
      assertTrue(e.getMessage().contains("127.0.0.1:" + port), e.getMessage());
      assertFalse(e.getMessage().contains("s3cret"), e.getMessage());
    }
  }

  @Test
  void aWrongPasswordIsAnErrorThatDoesNotShowIt() {
    // the test server has no password: AUTH is refused
    CheckpointStore wrong = RedisCheckpointStore.of(
        "redis://:s3cret-pw@127.0.0.1:" + LocalRedis.PORT + "/0", TIMEOUT);
    CheckpointException e = assertThrows(CheckpointException.class, () -> wrong.bytes("s"));
    assertFalse(e.getMessage().contains("s3cret"), e.getMessage());
  }

  @Test
  void aUrlThatIsNotRedisIsRefusedWithoutShowingIt() {
    for (String bad : new String[] {"amqp://u:s3cret@h:1/", "redis://:s3cret@h:1/x", "h:6379"}) {
      IllegalArgumentException e = assertThrows(IllegalArgumentException.class,
          () -> RedisCheckpointStore.of(bad, TIMEOUT));
      assertFalse(e.getMessage().contains("s3cret"), e.getMessage());
    }
  }

  @Test
  void theDatabaseOfTheUrlIsUsed() {
    String s = newSession();
    RedisCheckpointStore.of("redis://127.0.0.1:" + LocalRedis.PORT + "/1", TIMEOUT)
        .put(s, "patch.1", bytes(4, 1));
    try {
      assertEquals(0, store().bytes(s), "database 0 does not see database 1's keys");
    } finally {
      RedisCheckpointStore.of("redis://127.0.0.1:" + LocalRedis.PORT + "/1", TIMEOUT)
          .deleteSession(s);
    }
  }
}
