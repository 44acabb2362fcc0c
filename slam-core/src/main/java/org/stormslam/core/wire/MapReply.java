package org.stormslam.core.wire;

import org.stormslam.core.map.OccupancyMap;

/** A renderable map after a filter step (cells −1 unknown, 0..100 occupancy). */
public record MapReply(String session, long step, OccupancyMap map) implements WireMessage {

  public MapReply {
    WireMessage.checkName("session", session, WireFormat.MAX_SESSION_BYTES);
    WireMessage.checkCounter("step", step);
    if ((long) map.width() * map.height() > WireFormat.MAX_CELLS) {
      throw new IllegalArgumentException("map exceeds " + WireFormat.MAX_CELLS + " cells");
    }
    if (!Double.isFinite(map.resolution())
        || !Double.isFinite(map.originX())
        || !Double.isFinite(map.originY())) {
      throw new IllegalArgumentException("map resolution or origin is not finite");
    }
    for (byte c : map.cells()) {
      if (c < -1 || c > 100) {
        throw new IllegalArgumentException("cell value " + c + " outside -1..100");
      }
    }
  }
}
