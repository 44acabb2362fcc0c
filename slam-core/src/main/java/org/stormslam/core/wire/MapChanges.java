package org.stormslam.core.wire;

import java.util.List;

/**
 * A map reply of version 2 that carries only what changed since a map the gateway holds (the
 * map of {@code baseStep}): the new map's size and origin, where the base map's cell (0, 0)
 * lands in it ({@code baseColumn, baseRow}: the map may have grown), and the patches of cells
 * that differ. The receiver lays the base map into the new grid (cells it does not cover are
 * unknown), then writes the patches in order ({@link MapDiff#apply}).
 */
public record MapChanges(
    String session, long step, long baseStep, int width, int height, double resolution,
    double originX, double originY, int baseColumn, int baseRow, List<MapPatch> patches)
    implements WireMessage {

  public MapChanges {
    WireMessage.checkName("session", session, WireFormat.MAX_SESSION_BYTES);
    WireMessage.checkCounter("step", step);
    WireMessage.checkCounter("base step", baseStep);
    if (baseStep >= step) {
      throw new IllegalArgumentException("base step " + baseStep + " is not before step " + step);
    }
    MapReply.checkGeometry(width, height, resolution, originX, originY);
    for (MapPatch p : patches) {
      if ((long) p.column() + p.width() > width || (long) p.row() + p.height() > height) {
        throw new IllegalArgumentException("patch at (" + p.column() + ", " + p.row() + ") of "
            + p.width() + "x" + p.height() + " leaves the " + width + "x" + height + " map");
      }
    }
    patches = List.copyOf(patches);
  }

  /** Cells the patches carry. */
  public long patchCells() {
    long n = 0;
    for (MapPatch p : patches) {
      n += p.cells().length;
    }
    return n;
  }
}
