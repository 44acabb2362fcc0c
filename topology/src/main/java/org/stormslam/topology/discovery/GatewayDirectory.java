package org.stormslam.topology.discovery;

import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import java.nio.charset.StandardCharsets;
import java.util.Comparator;
import java.util.List;
import java.util.Map;
import java.util.concurrent.ConcurrentHashMap;
import java.util.concurrent.atomic.AtomicLong;
import org.apache.curator.framework.CuratorFramework;
import org.apache.curator.framework.recipes.cache.ChildData;
import org.apache.curator.framework.recipes.cache.CuratorCache;
import org.apache.curator.framework.recipes.cache.CuratorCacheListener;
import org.apache.curator.utils.ZKPaths;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.topology.broker.QueueSource;
import org.stormslam.topology.messages.MessageChecks;

/**
 * The gateways registered in ZooKeeper (docs/gateway-protocol.md, "Discovery"): ephemeral
 * znodes {@code /stormslam/gateways/<session>} holding a JSON record. Watched through a Curator
 * cache; records that do not parse, name another wire version or a queue other than the
 * session's are ignored and counted. Thread-safe: Curator's thread updates, anyone reads.
 */
public final class GatewayDirectory implements AutoCloseable {

  private static final Logger LOG = LoggerFactory.getLogger(GatewayDirectory.class);

  public static final String PATH = "/stormslam/gateways";
  /** Gateways must read version-2 map replies (changes); a version-1 gateway cannot. */
  public static final int WIRE_VERSION = org.stormslam.core.wire.WireFormat.VERSION;

  /** One registered gateway. {@code created} is the znode's creation time (ms). */
  public record Gateway(String session, String scanQueue, String rate, long created) {}

  private final CuratorCache cache;
  private final Map<String, Gateway> gateways = new ConcurrentHashMap<>();
  private final AtomicLong ignored = new AtomicLong();
  private final ObjectMapper json = new ObjectMapper();

  private GatewayDirectory(CuratorFramework client) {
    this.cache = CuratorCache.build(client, PATH);
    cache.listenable().addListener(CuratorCacheListener.builder()
        .forCreatesAndChanges((before, after) -> update(after))
        .forDeletes(this::remove)
        .build());
  }

  /** Starts watching (the client must be started). */
  public static GatewayDirectory watch(CuratorFramework client) {
    GatewayDirectory d = new GatewayDirectory(client);
    d.cache.start();
    return d;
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

  /** Records ignored so far (unparsable, unknown wire version, inconsistent). */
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
      gateways.put(name, g);
      LOG.info("gateway of session {} registered ({})", name, g.rate());
    } catch (IllegalArgumentException e) {
      ignored.incrementAndGet();
      gateways.remove(name);
      LOG.warn("gateway record {} ignored: {}", node.getPath(), e.getMessage());
    }
  }

  private void remove(ChildData node) {
    String name = ZKPaths.getNodeFromPath(node.getPath());
    if (gateways.remove(name) != null) {
      LOG.info("gateway of session {} is gone", name);
    }
  }

  Gateway parse(String znode, byte[] data, long created) {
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
    String session = record.path("session").asText("");
    MessageChecks.session(session);
    if (!session.equals(znode)) {
      throw new IllegalArgumentException("record of session " + session + " under " + znode);
    }
    int version = record.path("wire_version").asInt(-1);
    if (version != WIRE_VERSION) {
      throw new IllegalArgumentException("wire version " + version + ", this topology speaks "
          + WIRE_VERSION);
    }
    String queue = record.path("scan_queue").asText("");
    if (!queue.equals(QueueSource.scanQueue(session))) {
      throw new IllegalArgumentException("scan queue " + queue + " is not the session's");
    }
    String rate = record.path("rate").asText("lossless");
    if (!List.of("lossless", "realtime", "max").contains(rate)) {
      throw new IllegalArgumentException("unknown rate " + rate);
    }
    return new Gateway(session, queue, rate, created);
  }

  @Override
  public void close() {
    cache.close();
  }
}
