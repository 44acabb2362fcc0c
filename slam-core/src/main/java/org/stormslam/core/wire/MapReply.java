package org.stormslam.core.wire;

import org.stormslam.core.map.OccupancyMap;

/** A renderable map after a filter step (cells −1 unknown, 0..100 occupancy), whole. */
public record MapReply(String session, long step, OccupancyMap map) implements WireMessage {

  public MapReply {
    WireMessage.checkName("session", session, WireFormat.MAX_SESSION_BYTES);
    WireMessage.checkCounter("step", step);
    checkGeometry(map.width(), map.height(), map.resolution(), map.originX(), map.originY());
    checkCells(map.cells());
  }

  static void checkGeometry(int width, int height, double resolution, double originX,
      double originY) {
    if (width < 0 || height < 0 || (long) width * height > WireFormat.MAX_CELLS) {
      throw new IllegalArgumentException("map exceeds " + WireFormat.MAX_CELLS + " cells");
    }
    if (!(resolution > 0) || !Double.isFinite(resolution) || !Double.isFinite(originX)
        || !Double.isFinite(originY)) {
      throw new IllegalArgumentException("map resolution or origin is not finite and positive");
    }
  }

  static void checkCells(byte[] cells) {
    for (byte c : cells) {
      if (c < -1 || c > 100) {
        throw new IllegalArgumentException("cell value " + c + " outside -1..100");
      }
    }
  }
}
