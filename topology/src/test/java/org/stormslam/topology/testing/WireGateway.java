package org.stormslam.topology.testing;

import com.rabbitmq.client.Channel;
import com.rabbitmq.client.Connection;
import com.rabbitmq.client.ConnectionFactory;
import java.nio.charset.StandardCharsets;
import java.time.Duration;
import java.util.ArrayList;
import java.util.HashMap;
import java.util.List;
import java.util.Map;
import java.util.TreeMap;
import java.util.concurrent.BlockingQueue;
import java.util.concurrent.CountDownLatch;
import java.util.concurrent.LinkedBlockingQueue;
import java.util.concurrent.TimeUnit;
import org.apache.curator.framework.CuratorFramework;
import org.apache.zookeeper.CreateMode;
import org.stormslam.core.map.OccupancyMap;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.wire.MapAck;
import org.stormslam.core.wire.MapChanges;
import org.stormslam.core.wire.MapDiff;
import org.stormslam.core.wire.MapReply;
import org.stormslam.core.wire.PoseReply;
import org.stormslam.core.wire.ScanFrame;
import org.stormslam.core.wire.ScanRefusal;
import org.stormslam.core.wire.TrajectoryReply;
import org.stormslam.core.wire.WireCodec;
import org.stormslam.core.wire.WireMessage;

/**
 * The gateway's side of docs/gateway-protocol.md in Java, for the topology's tests: registers
 * the session in ZooKeeper, sends scans losslessly with a window (sending the unanswered ones
 * again after {@link #RESEND_AFTER} without a reply, as the gateway does), collects the replies, and
 * assembles the maps that come as changes, acknowledging each map (so the topology's tests check
 * the final map of the changes path against the serial core). (The real gateway is Python; the
 * end-to-end test drives that one.)
 */
public final class WireGateway {

  /** Everything the topology answered. */
  public record Replies(Map<Long, PoseReply> poses, MapReply map, TrajectoryReply trajectory,
      List<ScanRefusal> refusals) {}

  /** Lossless: how long without a reply before the unanswered scans are sent again. */
  public static final Duration RESEND_AFTER = Duration.ofSeconds(4);

  private WireGateway() {}

  public static Replies replay(String amqpUrl, CuratorFramework zk, String session,
      List<LaserReading> readings, int window, Duration timeout) throws Exception {
    return replay(amqpUrl, zk, session, readings, "lossless", window, Map.of(), timeout);
  }

  /**
   * @param rate as the gateway's {@code --rate}: lossless keeps {@code window} scans in
   *     flight; realtime and max send without waiting and expect an answer to the last scan
   * @param junkBefore frames to publish before the scan of a given sequence (bad input)
   */
  public static Replies replay(String amqpUrl, CuratorFramework zk, String session,
      List<LaserReading> readings, String rate, int window, Map<Integer, List<byte[]>> junkBefore,
      Duration timeout) throws Exception {
    return replay(amqpUrl, zk, session, readings, rate, window, junkBefore, timeout,
        new Progress(), -1);
  }

  /**
   * What a gateway was answered and the maps it assembled: kept across its restart, as the
   * gateway's journal keeps them for {@code replay --resume}.
   */
  public static final class Progress {
    final Map<Long, PoseReply> poses = new TreeMap<>();
    final List<ScanRefusal> refusals = new ArrayList<>();
    final Map<Long, OccupancyMap> assembled = new HashMap<>();
    MapReply map;
    TrajectoryReply trajectory;
    long lastStep = -1;
    int pauseBefore = -1;
    CountDownLatch paused;
    CountDownLatch resume;

    /**
     * Once every scan before {@code sequence} is answered, the gateway sends nothing more —
     * registered all the while, as a robot standing still — and counts {@code paused} down
     * until {@code resume} is counted down.
     */
    public Progress pauseBefore(int sequence, CountDownLatch paused, CountDownLatch resume) {
      this.pauseBefore = sequence;
      this.paused = paused;
      this.resume = resume;
      return this;
    }
  }

  /**
   * A replay that goes on from {@code progress} (the first scan not yet answered) and, when
   * {@code stopAfter} ≥ 0, goes away once that scan is answered — as a killed gateway: its
   * znode gone, its queues left for the one that resumes the session.
   */
  public static Replies replay(String amqpUrl, CuratorFramework zk, String session,
      List<LaserReading> readings, String rate, int window, Map<Integer, List<byte[]>> junkBefore,
      Duration timeout, Progress progress, long stopAfter) throws Exception {
    boolean lossless = rate.equals("lossless");
    ConnectionFactory factory = new ConnectionFactory();
    factory.setUri(amqpUrl);
    String scans = "stormslam." + session + ".scans";
    String replies = "stormslam." + session + ".replies";
    String acks = "stormslam." + session + ".acks";
    Map<Long, OccupancyMap> assembled = progress.assembled;
    String znode = "/stormslam/gateways/" + session;
    BlockingQueue<byte[]> inbox = new LinkedBlockingQueue<>();
    try (Connection connection = factory.newConnection("test-gateway-" + session)) {
      Channel channel = connection.createChannel();
      channel.queueDeclare(scans, false, false, false, null);
      channel.queueDeclare(replies, false, false, false, null);
      channel.queueDeclare(acks, false, false, false, null);
      channel.basicConsume(replies, true, (tag, d) -> inbox.add(d.getBody()), tag -> { });
      String record = "{\"session\": \"" + session + "\", \"broker_url\": \"amqp://127.0.0.1/\","
          + " \"scan_queue\": \"" + scans + "\", \"reply_queue\": \"" + replies + "\","
          + " \"wire_version\": 2, \"rate\": \"" + rate + "\"}";
      zk.create().creatingParentsIfNeeded().withMode(CreateMode.EPHEMERAL)
          .forPath(znode, record.getBytes(StandardCharsets.UTF_8));
      Map<Long, PoseReply> poses = progress.poses;
      MapReply map = progress.map;
      TrajectoryReply trajectory = progress.trajectory;
      long answered = poses.isEmpty() ? -1 : ((TreeMap<Long, PoseReply>) poses).lastKey();
      int sent = (int) answered + 1;
      long lastStep = progress.lastStep;
      long deadline = System.nanoTime() + timeout.toNanos();
      long lastReply = System.nanoTime();
      while (stopAfter >= 0 ? !poses.containsKey(stopAfter)
          : !poses.containsKey(readings.size() - 1L) || map == null || map.step() < lastStep
              || trajectory == null || trajectory.step() < lastStep || !trajectory.settled()) {
        if (sent == progress.pauseBefore && answered == sent - 1) {
          progress.pauseBefore = -1;
          progress.paused.countDown();
          if (!progress.resume.await(timeout.toNanos(), TimeUnit.NANOSECONDS)) {
            throw new AssertionError("session " + session + " paused for longer than " + timeout);
          }
          deadline = System.nanoTime() + timeout.toNanos();
          lastReply = System.nanoTime();
          continue;
        }
        if (sent < readings.size() && sent != progress.pauseBefore
            && (!lossless || sent - answered - 1 < window)) {
          for (byte[] junk : junkBefore.getOrDefault(sent, List.of())) {
            channel.basicPublish("", scans, null, junk);
          }
          channel.basicPublish("", scans, null,
              WireCodec.encode(new ScanFrame(session, sent, readings.get(sent))));
          sent++;
          continue;
        }
        long wait = Math.min(deadline, lastReply + RESEND_AFTER.toNanos()) - System.nanoTime();
        byte[] bytes = inbox.poll(Math.max(1, wait), TimeUnit.NANOSECONDS);
        if (bytes == null && lossless && System.nanoTime() < deadline) {
          // a lost worker took scans with it: the cloud discards those it has already
          for (long q = answered + 1; q < sent; q++) {
            channel.basicPublish("", scans, null,
                WireCodec.encode(new ScanFrame(session, q, readings.get((int) q))));
          }
          lastReply = System.nanoTime();
          continue;
        }
        if (bytes == null) {
          throw new AssertionError("no reply within " + timeout + ": " + (answered + 1) + " of "
              + readings.size() + " scans answered, map " + (map == null ? "none" : map.step())
              + ", trajectory " + (trajectory == null ? "none" : trajectory.step())
              + ", last step " + lastStep);
        }
        lastReply = System.nanoTime();
        WireMessage m = WireCodec.decode(bytes);
        if (m instanceof PoseReply p) {
          poses.put(p.sequence(), p);
          answered = Math.max(answered, p.sequence());
          lastStep = Math.max(lastStep, p.step());
        } else if (m instanceof MapReply r) {
          map = r;
          assembled.put(r.step(), r.map());
          channel.basicPublish("", acks, null, WireCodec.encode(new MapAck(session, r.step(), false)));
        } else if (m instanceof MapChanges c) {
          OccupancyMap base = assembled.get(c.baseStep());
          if (base == null) {
            throw new AssertionError("changes of step " + c.step() + " on step " + c.baseStep()
                + ", which was never acknowledged");
          }
          map = new MapReply(session, c.step(), MapDiff.apply(base, c));
          assembled.put(c.step(), map.map());
          channel.basicPublish("", acks, null, WireCodec.encode(new MapAck(session, c.step(), false)));
        } else if (m instanceof TrajectoryReply r && (trajectory == null
            || r.step() > trajectory.step()
            || (r.step() == trajectory.step() && (r.settled() || !trajectory.settled())))) {
          // as the gateway keeps it: a provisional one does not undo the settling of its step
          trajectory = r;
        } else if (m instanceof ScanRefusal r) {
          progress.refusals.add(r);
        }
      }
      zk.delete().forPath(znode);
      progress.map = map;
      progress.trajectory = trajectory;
      progress.lastStep = lastStep;
      if (stopAfter < 0) {
        channel.queueDelete(scans);
        channel.queueDelete(replies);
        channel.queueDelete(acks);
      }
      return new Replies(poses, map, trajectory, List.copyOf(progress.refusals));
    }
  }
}
