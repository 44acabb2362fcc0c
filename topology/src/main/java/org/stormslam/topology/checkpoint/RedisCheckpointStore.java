package org.stormslam.topology.checkpoint;

import java.net.URI;
import java.net.URISyntaxException;
import java.nio.charset.StandardCharsets;
import java.time.Duration;
import java.util.ArrayList;
import java.util.Collection;
import java.util.HashSet;
import java.util.List;
import java.util.Map;
import java.util.Set;
import java.util.TreeSet;
import java.util.concurrent.ConcurrentHashMap;
import java.util.function.Function;
import org.apache.commons.pool2.impl.GenericObjectPoolConfig;
import redis.clients.jedis.Connection;
import redis.clients.jedis.DefaultJedisClientConfig;
import redis.clients.jedis.RedisClient;
import redis.clients.jedis.exceptions.JedisException;
import redis.clients.jedis.params.ScanParams;
import redis.clients.jedis.resps.ScanResult;

/**
 * A {@link CheckpointStore} in a Redis server: outlives every worker JVM, so a restarted worker
 * finds its session's checkpoints. A session is two Redis keys, {@code stormslam:{S}:parts} (a
 * hash: checkpoint key → bytes) and {@code stormslam:{S}:bytes} (the sum of the values'
 * lengths, kept by the same script that writes or deletes a value, so {@link #bytes} is one
 * GET); both expire {@link #SESSION_TTL} after the session's last write, so the checkpoints of a
 * topology that died are not kept for ever. Every call is bounded by the timeout (connect,
 * read, and the wait for a pooled connection); a failure is a {@link CheckpointException}
 * naming host:port.
 */
public final class RedisCheckpointStore implements CheckpointStore {

  /** How long the checkpoints of a session outlive its last write. */
  public static final Duration SESSION_TTL = Duration.ofDays(1);

  /** Connections per store: the bolts of one worker (tasks, resampler, dispatcher). */
  private static final int POOL_SIZE = 8;

  // KEYS: parts, bytes; ARGV: ttl ms, then field, value pairs. HSTRLEN is 0 for a new field.
  private static final byte[] PUT = utf8("""
      local grown = 0
      for i = 2, #ARGV, 2 do
        grown = grown + string.len(ARGV[i + 1]) - redis.call('HSTRLEN', KEYS[1], ARGV[i])
        redis.call('HSET', KEYS[1], ARGV[i], ARGV[i + 1])
      end
      redis.call('INCRBY', KEYS[2], grown)
      redis.call('PEXPIRE', KEYS[1], ARGV[1])
      redis.call('PEXPIRE', KEYS[2], ARGV[1])
      return 0""");
  // KEYS: parts, bytes; ARGV: fields
  private static final byte[] DELETE = utf8("""
      local shrunk = 0
      for i = 1, #ARGV do
        local old = redis.call('HSTRLEN', KEYS[1], ARGV[i])
        if redis.call('HDEL', KEYS[1], ARGV[i]) == 1 then
          shrunk = shrunk + old
        end
      end
      redis.call('DECRBY', KEYS[2], shrunk)
      return 0""");
  /** Entries or bytes per script call, so that no call holds the server for long. */
  private static final int BATCH_ENTRIES = 512;
  private static final long BATCH_BYTES = 16L << 20;

  /** One store per URL and timeout in a JVM: every bolt of a worker shares its pool. */
  private static final Map<String, RedisCheckpointStore> SHARED = new ConcurrentHashMap<>();

  private final RedisClient client;
  private final String where;

  private RedisCheckpointStore(URI uri, Duration timeout) {
    this.where = uri.getHost() + ":" + port(uri);
    int ms = (int) Math.min(Integer.MAX_VALUE, timeout.toMillis());
    DefaultJedisClientConfig.Builder config = DefaultJedisClientConfig.builder()
        .connectionTimeoutMillis(ms).socketTimeoutMillis(ms).database(database(uri))
        .clientName("stormslam-checkpoints");
    String userInfo = uri.getUserInfo();
    if (userInfo != null) {
      // redis://:PASSWORD@… (the default user) or redis://USER:PASSWORD@… (an ACL user)
      int colon = userInfo.indexOf(':');
      String user = colon < 0 ? "" : userInfo.substring(0, colon);
      config.password(colon < 0 ? userInfo : userInfo.substring(colon + 1));
      if (!user.isEmpty()) {
        config.user(user);
      }
    }
    GenericObjectPoolConfig<Connection> pool = new GenericObjectPoolConfig<>();
    pool.setMaxTotal(POOL_SIZE);
    pool.setMaxWait(timeout);
    pool.setJmxEnabled(false);
    this.client = RedisClient.builder().hostAndPort(uri.getHost(), port(uri))
        .clientConfig(config.build()).poolConfig(pool).build();
  }

  /**
   * The store of {@code url} ({@code redis://[[USER]:PASSWORD@]HOST[:PORT][/DB]}), every call
   * bounded by {@code timeout}; shared by every caller of this JVM with the same arguments.
   *
   * @throws IllegalArgumentException when the URL is not such a URL (the message without it:
   *     it may carry a password)
   */
  public static RedisCheckpointStore of(String url, Duration timeout) {
    URI uri = parse(url);
    return SHARED.computeIfAbsent(url + " " + timeout.toMillis(),
        k -> new RedisCheckpointStore(uri, timeout));
  }

  /** host:port, for messages. */
  public String where() {
    return where;
  }

  @Override
  public void put(String session, String key, byte[] value) {
    putAll(session, Map.of(key, value));
  }

  /** In one script call per batch: each batch is written whole or not at all. */
  @Override
  public void putAll(String session, Map<String, byte[]> values) {
    List<byte[]> args = new ArrayList<>();
    args.add(utf8(Long.toString(SESSION_TTL.toMillis())));
    long bytes = 0;
    for (Map.Entry<String, byte[]> e : values.entrySet()) {
      args.add(utf8(e.getKey()));
      args.add(e.getValue());
      bytes += e.getValue().length;
      if (args.size() > 2 * BATCH_ENTRIES || bytes > BATCH_BYTES) {
        List<byte[]> batch = List.copyOf(args);
        call("put " + (batch.size() / 2) + " keys",
            r -> r.eval(PUT, List.of(parts(session), size(session)), batch));
        args.subList(1, args.size()).clear();
        bytes = 0;
      }
    }
    if (args.size() > 1) {
      call("put " + (args.size() / 2) + " keys",
          r -> r.eval(PUT, List.of(parts(session), size(session)), args));
    }
  }

  @Override
  public byte[] get(String session, String key) {
    return call("get " + key, r -> r.hget(parts(session), utf8(key)));
  }

  /** In one HMGET per batch. */
  @Override
  public List<byte[]> getAll(String session, List<String> keys) {
    List<byte[]> values = new ArrayList<>(keys.size());
    for (int from = 0; from < keys.size(); from += BATCH_ENTRIES) {
      byte[][] fields = keys.subList(from, Math.min(keys.size(), from + BATCH_ENTRIES)).stream()
          .map(RedisCheckpointStore::utf8).toArray(byte[][]::new);
      values.addAll(call("get " + fields.length + " keys",
          r -> r.hmget(parts(session), fields)));
    }
    return values;
  }

  @Override
  public boolean has(String session, String key) {
    return call("has " + key, r -> r.hexists(parts(session), utf8(key)));
  }

  @Override
  public void delete(String session, String key) {
    deleteAll(session, List.of(key));
  }

  @Override
  public void deleteAll(String session, Collection<String> keys) {
    List<byte[]> fields = new ArrayList<>();
    for (String k : keys) {
      fields.add(utf8(k));
      if (fields.size() == BATCH_ENTRIES) {
        List<byte[]> batch = List.copyOf(fields);
        call("delete " + batch.size() + " keys",
            r -> r.eval(DELETE, List.of(parts(session), size(session)), batch));
        fields.clear();
      }
    }
    if (!fields.isEmpty()) {
      call("delete " + fields.size() + " keys",
          r -> r.eval(DELETE, List.of(parts(session), size(session)), fields));
    }
  }

  @Override
  public Set<String> keys(String session) {
    Set<byte[]> fields = call("keys", r -> r.hkeys(parts(session)));
    Set<String> keys = new HashSet<>();
    for (byte[] f : fields) {
      keys.add(new String(f, StandardCharsets.UTF_8));
    }
    return keys;
  }

  @Override
  public long bytes(String session) {
    byte[] n = call("bytes", r -> r.get(size(session)));
    return n == null ? 0 : Long.parseLong(new String(n, StandardCharsets.US_ASCII));
  }

  @Override
  public void deleteSession(String session) {
    call("delete session", r -> r.del(parts(session), size(session)));
  }

  @Override
  public Set<String> sessions() {
    return call("sessions", r -> {
      Set<String> sessions = new TreeSet<>();
      ScanParams match = new ScanParams().match(PREFIX + "*" + PARTS).count(500);
      String cursor = ScanParams.SCAN_POINTER_START;
      do {
        ScanResult<String> page = r.scan(cursor, match);
        for (String key : page.getResult()) {
          sessions.add(key.substring(PREFIX.length(), key.length() - PARTS.length()));
        }
        cursor = page.getCursor();
      } while (!cursor.equals(ScanParams.SCAN_POINTER_START));
      return sessions;
    });
  }

  private <T> T call(String what, Function<RedisClient, T> command) {
    try {
      return command.apply(client);
    } catch (JedisException e) {
      throw new CheckpointException("checkpoint store redis " + where + ": " + what
          + " failed: " + e.getMessage(), e);
    }
  }

  // the hash tag {session} keeps a session's keys on one node of a Redis Cluster
  private static final String PREFIX = "stormslam:{";
  private static final String PARTS = "}:parts";

  private static byte[] parts(String session) {
    return utf8(PREFIX + session + PARTS);
  }

  private static byte[] size(String session) {
    return utf8("stormslam:{" + session + "}:bytes");
  }

  private static byte[] utf8(String s) {
    return s.getBytes(StandardCharsets.UTF_8);
  }

  /**
   * Checks that {@code url} is a Redis URL this store takes.
   *
   * @throws IllegalArgumentException naming what is wrong, without the URL (it may carry a
   *     password)
   */
  public static void checkUrl(String url) {
    parse(url);
  }

  private static URI parse(String url) {
    URI uri;
    try {
      uri = new URI(url);
    } catch (URISyntaxException e) {
      throw new IllegalArgumentException("the Redis URL is not a URL (redis://HOST:PORT/DB)");
    }
    if (!"redis".equals(uri.getScheme()) || uri.getHost() == null) {
      throw new IllegalArgumentException("the Redis URL must be redis://[:PASSWORD@]HOST[:PORT]"
          + "[/DB], not " + uri.getScheme() + "://…");
    }
    database(uri);
    return uri;
  }

  private static int port(URI uri) {
    return uri.getPort() < 0 ? 6379 : uri.getPort();
  }

  private static int database(URI uri) {
    String path = uri.getPath() == null ? "" : uri.getPath().replaceFirst("^/", "");
    if (path.isEmpty()) {
      return 0;
    }
    try {
      int db = Integer.parseInt(path);
      if (db >= 0) {
        return db;
      }
    } catch (NumberFormatException e) {
      // the message below
    }
    throw new IllegalArgumentException("the Redis URL's database must be a number ≥ 0: /" + path);
  }
}
