package org.stormslam.topology.discovery;

import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import java.nio.charset.StandardCharsets;
import java.util.Comparator;
import java.util.List;
import java.util.Map;
import java.util.Optional;
import java.util.concurrent.ConcurrentHashMap;
import java.util.concurrent.ExecutorService;
import java.util.concurrent.Executors;
import java.util.concurrent.atomic.AtomicLong;
import org.apache.curator.RetryPolicy;
import org.apache.curator.framework.CuratorFramework;
import org.apache.curator.framework.CuratorFrameworkFactory;
import org.apache.curator.framework.recipes.cache.ChildData;
import org.apache.curator.framework.recipes.cache.CuratorCache;
import org.apache.curator.framework.recipes.cache.CuratorCacheListener;
import org.apache.curator.utils.ZKPaths;
import org.apache.zookeeper.data.ACL;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.topology.broker.QueueSource;
import org.stormslam.topology.messages.MessageChecks;

/**
 * The gateways registered in ZooKeeper (docs/gateway-protocol.md, "Discovery"): ephemeral
 * znodes {@code /stormslam/gateways/<session>} holding a JSON record. Watched through a Curator
 * cache; records that do not parse, are larger than {@value #MAX_RECORD_BYTES} bytes, name
 * another wire version or a queue other than the session's are ignored and counted (one WARN
 * line each). With the registry's {@link ZkDigest} credentials, so is a record that was not made
 * with them (its ACL is not theirs): only gateways holding the credentials are served.
 * Thread-safe: one thread of its own updates, anyone reads.
 */
public final class GatewayDirectory implements AutoCloseable {

  private static final Logger LOG = LoggerFactory.getLogger(GatewayDirectory.class);

  public static final String PATH = "/stormslam/gateways";
  /** Gateways must read version-2 map replies (changes); a version-1 gateway cannot. */
  public static final int WIRE_VERSION = org.stormslam.core.wire.WireFormat.VERSION;
  /** A gateway's record is about 300 bytes; ZooKeeper would take a megabyte. */
  public static final int MAX_RECORD_BYTES = 4096;
  /** The longest piece of a record quoted in a WARN line. */
  private static final int MAX_QUOTED = 200;

  /** One registered gateway. {@code created} is the znode's creation time (ms). */
  public record Gateway(String session, String scanQueue, String rate, long created) {}

  private final CuratorFramework client;
  private final Optional<ZkDigest> digest;
  private final CuratorCache cache;
  /** Where the records are looked at: reading a record's ACL blocks, Curator's thread must not. */
  private final ExecutorService updates;
  private final Map<String, Gateway> gateways = new ConcurrentHashMap<>();
  private final AtomicLong ignored = new AtomicLong();
  private final ObjectMapper json = new ObjectMapper();

  private GatewayDirectory(CuratorFramework client, Optional<ZkDigest> digest) {
    this.client = client;
    this.digest = digest;
    this.cache = CuratorCache.build(client, PATH);
    this.updates = Executors.newSingleThreadExecutor(r -> {
      Thread t = new Thread(r, "gateway-directory");
      t.setDaemon(true);
      return t;
    });
    cache.listenable().addListener(CuratorCacheListener.builder()
        .forCreatesAndChanges((before, after) -> update(after))
        .forDeletes(this::remove)
        .build(), updates);
  }

  /** Starts watching, accepting any well-formed record (the client must be started). */
  public static GatewayDirectory watch(CuratorFramework client) {
    return watch(client, Optional.empty());
  }

  /**
   * Starts watching through {@code client} (started, and authenticated with {@code digest} when
   * there is one: {@link #client}); with {@code digest} only the records made with it count.
   */
  public static GatewayDirectory watch(CuratorFramework client, Optional<ZkDigest> digest) {
    GatewayDirectory d = new GatewayDirectory(client, digest);
    d.cache.start();
    return d;
  }

  /** A client (not started) of {@code connect}, authenticated with {@code digest} if present. */
  public static CuratorFramework client(String connect, int timeoutMs, RetryPolicy retry,
      Optional<ZkDigest> digest) {
    CuratorFrameworkFactory.Builder builder = CuratorFrameworkFactory.builder()
        .connectString(connect).sessionTimeoutMs(timeoutMs).connectionTimeoutMs(timeoutMs)
        .retryPolicy(retry);
    digest.ifPresent(d -> d.authorize(builder));
    return builder.build();
  }

  /** The gateways registered now, oldest first. */
  public List<Gateway> gateways() {
    return gateways.values().stream()
        .sorted(Comparator.comparingLong(Gateway::created).thenComparing(Gateway::session))
        .toList();
  }

  public boolean contains(String session) {
    return gateways.containsKey(session);
  }

  /** Records ignored so far (unparsable, oversized, unknown wire version, inconsistent, foreign). */
  public long ignored() {
    return ignored.get();
  }

  private void update(ChildData node) {
    if (!PATH.equals(ZKPaths.getPathAndNode(node.getPath()).getPath())) {
      return;
    }
    String name = ZKPaths.getNodeFromPath(node.getPath());
    try {
      Gateway g = parse(name, node.getData(), node.getStat() == null ? 0 : node.getStat().getCtime());
      digest.ifPresent(d -> checkMadeWith(d, node.getPath()));
      gateways.put(name, g);
      LOG.info("gateway of session {} registered ({})", name, g.rate());
    } catch (IllegalArgumentException e) {
      ignored.incrementAndGet();
      gateways.remove(name);
      LOG.warn("gateway record {} ignored: {}", quoted(node.getPath()), quoted(e.getMessage()));
    }
  }

  /**
   * A record made with the credentials carries their ACL. (Anyone may read it; a process
   * without the credentials can only have made it under a parent it could write, one an earlier
   * run without credentials left open.)
   */
  private void checkMadeWith(ZkDigest d, String path) {
    List<ACL> acl;
    try {
      acl = client.getACL().forPath(path);
    } catch (Exception e) {
      throw new IllegalArgumentException("cannot read its ACL: " + e);
    }
    if (!d.owns(acl)) {
      throw new IllegalArgumentException("not made with the registry's credentials (user "
          + d.user() + "): its ACL is not theirs");
    }
  }

  /** {@code s} on one line and at most {@value #MAX_QUOTED} characters: records are anyone's. */
  static String quoted(String s) {
    String line = String.valueOf(s).replaceAll("\\p{Cntrl}", "?");
    return line.length() <= MAX_QUOTED ? line : line.substring(0, MAX_QUOTED) + "...";
  }

  private void remove(ChildData node) {
    String name = ZKPaths.getNodeFromPath(node.getPath());
    if (gateways.remove(name) != null) {
      LOG.info("gateway of session {} is gone", name);
    }
  }

  Gateway parse(String znode, byte[] data, long created) {
    if (data != null && data.length > MAX_RECORD_BYTES) {
      throw new IllegalArgumentException("a record of " + data.length + " bytes, above "
          + MAX_RECORD_BYTES);
    }
    JsonNode record;
    try {
      record = json.readTree(new String(data == null ? new byte[0] : data,
          StandardCharsets.UTF_8));
    } catch (Exception e) {
      throw new IllegalArgumentException("not JSON");
    }
    if (record == null || !record.isObject()) {
      throw new IllegalArgumentException("not a JSON object");
    }
    String session = text(record, "session");
    MessageChecks.session(session);
    if (!session.equals(znode)) {
      throw new IllegalArgumentException("record of session " + session + " under " + znode);
    }
    JsonNode version = record.path("wire_version");
    if (!version.isInt() || version.intValue() != WIRE_VERSION) {
      throw new IllegalArgumentException("wire version " + version + ", this topology speaks "
          + WIRE_VERSION);
    }
    String queue = text(record, "scan_queue");
    if (!queue.equals(QueueSource.scanQueue(session))) {
      throw new IllegalArgumentException("scan queue " + queue + " is not the session's");
    }
    String rate = record.has("rate") ? text(record, "rate") : "lossless";
    if (!List.of("lossless", "realtime", "max").contains(rate)) {
      throw new IllegalArgumentException("unknown rate " + rate);
    }
    return new Gateway(session, queue, rate, created);
  }

  /** The string field {@code name} of {@code record}: a number or an object there is no name. */
  private static String text(JsonNode record, String name) {
    JsonNode field = record.path(name);
    if (!field.isTextual()) {
      throw new IllegalArgumentException(name + " is " + (field.isMissingNode() ? "missing"
          : "not a string: " + field));
    }
    return field.textValue();
  }

  @Override
  public void close() {
    cache.close();
    updates.shutdownNow();
  }
}
