package org.stormslam.core.wire;

import java.util.Iterator;
import java.util.LinkedHashMap;
import java.util.Map;
import org.stormslam.core.map.OccupancyMap;

/**
 * The cloud's side of "maps as changes" for one session (docs/gateway-protocol.md): each new
 * map goes out as the changes since the last map the gateway acknowledged, or whole when the
 * gateway has acknowledged none yet (session start, a gateway that does not acknowledge), when
 * it asked for a whole map (a gap), or when the changes would not be smaller. Keeps the last
 * {@link #KEPT} maps sent, so an acknowledgement may name any of them. Not thread-safe: one
 * owner (the send bolt's executor).
 */
public final class MapStream {

  /** Maps kept for acknowledgements that are still on the way. */
  public static final int KEPT = 4;

  private final String session;
  private final Map<Long, OccupancyMap> sent = new LinkedHashMap<>();
  private long baseStep = -1;
  private OccupancyMap base;
  private MapReply latest;
  private boolean wholeRequested;

  public MapStream(String session) {
    this.session = session;
  }

  /** What to send for {@code reply}, a map of this session newer than the ones before. */
  public WireMessage next(MapReply reply) {
    latest = reply;
    wholeRequested = false;
    remember(reply.step(), reply.map());
    if (base == null || baseStep >= reply.step()) {
      return reply;
    }
    MapChanges changes = MapDiff.between(session, baseStep, base, reply.step(), reply.map());
    if (changes == null || MapDiff.patchBytes(changes) >= reply.map().cells().length) {
      return reply;
    }
    return changes;
  }

  /**
   * Takes an acknowledgement from the gateway. An acknowledged map becomes the base of the next
   * changes; a request for a whole map forgets the base, and {@link #resend} then answers it.
   * Returns false for one that does not fit (an unknown or older step): it changes nothing.
   */
  public boolean acknowledge(MapAck ack) {
    if (ack.wholeRequested()) {
      base = null;
      baseStep = -1;
      wholeRequested = true;
      return true;
    }
    OccupancyMap map = sent.get(ack.step());
    if (map == null || ack.step() <= baseStep) {
      return false;
    }
    base = map;
    baseStep = ack.step();
    for (Iterator<Long> it = sent.keySet().iterator(); it.hasNext(); ) {
      if (it.next() < baseStep) {
        it.remove();
      }
    }
    return true;
  }

  /** The newest map, whole, when the gateway asked for one since it was sent; else null. */
  public MapReply resend() {
    if (!wholeRequested || latest == null) {
      return null;
    }
    wholeRequested = false;
    return latest;
  }

  private void remember(long step, OccupancyMap map) {
    sent.put(step, map);
    for (Iterator<Long> it = sent.keySet().iterator(); sent.size() > KEPT; ) {
      it.next();
      it.remove();
    }
  }
}
