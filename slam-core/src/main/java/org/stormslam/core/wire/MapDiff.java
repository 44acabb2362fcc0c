package org.stormslam.core.wire;

import java.util.ArrayList;
import java.util.Arrays;
import java.util.List;
import org.stormslam.core.map.OccupancyMap;

/**
 * The changes between two maps of a session ({@link MapChanges}) and their application. The
 * new map is cut into tiles of {@link #TILE} × {@link #TILE} cells (the map builder's patch
 * size); a tile with any changed cell travels as the smallest rectangle that holds its changes.
 * {@code apply(base, between(base, next))} equals {@code next} cell for cell, whatever the
 * offset chosen between the two grids.
 */
public final class MapDiff {

  public static final int TILE = 32;
  /** Bytes of a patch header on the wire: u32 column, u32 row, u16 width, u16 height. */
  public static final int PATCH_HEADER_BYTES = 12;

  private MapDiff() {}

  /**
   * The changes that turn {@code base} (the map of {@code baseStep}) into {@code next}, or null
   * when the two grids do not line up (another resolution) and only a whole map will do.
   */
  public static MapChanges between(String session, long baseStep, OccupancyMap base, long step,
      OccupancyMap next) {
    if (Double.compare(base.resolution(), next.resolution()) != 0) {
      return null;
    }
    int baseColumn = (int) Math.round((base.originX() - next.originX()) / next.resolution());
    int baseRow = (int) Math.round((base.originY() - next.originY()) / next.resolution());
    byte[] laid = laid(base, next.width(), next.height(), baseColumn, baseRow);
    List<MapPatch> patches = new ArrayList<>();
    for (int j0 = 0; j0 < next.height(); j0 += TILE) {
      for (int i0 = 0; i0 < next.width(); i0 += TILE) {
        MapPatch p = changedRectangle(laid, next, i0, j0);
        if (p != null) {
          patches.add(p);
        }
      }
    }
    return new MapChanges(session, step, baseStep, next.width(), next.height(),
        next.resolution(), next.originX(), next.originY(), baseColumn, baseRow, patches);
  }

  /** The map {@code changes} describe, given the map of its base step. */
  public static OccupancyMap apply(OccupancyMap base, MapChanges changes) {
    int w = changes.width();
    byte[] cells = laid(base, w, changes.height(), changes.baseColumn(), changes.baseRow());
    for (MapPatch p : changes.patches()) {
      for (int r = 0; r < p.height(); r++) {
        System.arraycopy(p.cells(), r * p.width(), cells, (p.row() + r) * w + p.column(),
            p.width());
      }
    }
    return new OccupancyMap(w, changes.height(), changes.resolution(), changes.originX(),
        changes.originY(), cells);
  }

  /** Bytes of the body after the common fields: what the patches cost on the wire. */
  public static long patchBytes(MapChanges changes) {
    return changes.patches().size() * (long) PATCH_HEADER_BYTES + changes.patchCells();
  }

  /** A width × height grid of unknown cells with {@code base} copied in at (column, row). */
  private static byte[] laid(OccupancyMap base, int width, int height, int column, int row) {
    byte[] cells = new byte[width * height];
    Arrays.fill(cells, OccupancyMap.UNKNOWN);
    int i0 = Math.max(0, column);
    int i1 = (int) Math.min(width, (long) column + base.width());
    for (int j = Math.max(0, row); j < Math.min(height, (long) row + base.height()); j++) {
      if (i1 > i0) {
        System.arraycopy(base.cells(), (j - row) * base.width() + (i0 - column), cells,
            j * width + i0, i1 - i0);
      }
    }
    return cells;
  }

  /** The smallest rectangle of the tile at (i0, j0) holding every cell that differs, or null. */
  private static MapPatch changedRectangle(byte[] laid, OccupancyMap next, int i0, int j0) {
    int w = next.width();
    byte[] now = next.cells();
    int iEnd = Math.min(w, i0 + TILE);
    int jEnd = Math.min(next.height(), j0 + TILE);
    int minI = Integer.MAX_VALUE;
    int maxI = -1;
    int minJ = Integer.MAX_VALUE;
    int maxJ = -1;
    for (int j = j0; j < jEnd; j++) {
      int row = j * w;
      for (int i = i0; i < iEnd; i++) {
        if (laid[row + i] != now[row + i]) {
          minI = Math.min(minI, i);
          maxI = Math.max(maxI, i);
          minJ = Math.min(minJ, j);
          maxJ = j;
        }
      }
    }
    if (maxI < 0) {
      return null;
    }
    int pw = maxI - minI + 1;
    int ph = maxJ - minJ + 1;
    byte[] cells = new byte[pw * ph];
    for (int r = 0; r < ph; r++) {
      System.arraycopy(now, (minJ + r) * w + minI, cells, r * pw, pw);
    }
    return new MapPatch(minI, minJ, pw, ph, cells);
  }
}
