package org.stormslam.core.wire;

import java.util.Arrays;

/**
 * A rectangle of map cells: {@code width × height} cells whose lower-left cell is
 * (column, row) of the map, row-major from the bottom row, like the map's own cells.
 */
public record MapPatch(int column, int row, int width, int height, byte[] cells) {

  public MapPatch {
    if (column < 0 || row < 0) {
      throw new IllegalArgumentException("patch at (" + column + ", " + row + ") is outside the map");
    }
    if (width < 1 || height < 1 || width > WireFormat.MAX_PATCH_SIDE
        || height > WireFormat.MAX_PATCH_SIDE) {
      throw new IllegalArgumentException("patch of " + width + "x" + height + " cells");
    }
    if ((long) width * height != cells.length) {
      throw new IllegalArgumentException(
          "patch " + width + "x" + height + " does not hold " + cells.length + " cells");
    }
    MapReply.checkCells(cells);
  }

  @Override
  public boolean equals(Object o) {
    return o instanceof MapPatch p && p.column == column && p.row == row && p.width == width
        && p.height == height && Arrays.equals(p.cells, cells);
  }

  @Override
  public int hashCode() {
    return 31 * (31 * column + row) + Arrays.hashCode(cells);
  }
}
