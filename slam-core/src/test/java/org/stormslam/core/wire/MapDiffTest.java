package org.stormslam.core.wire;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertNull;

import org.junit.jupiter.api.Test;
import org.stormslam.core.map.OccupancyMap;

class MapDiffTest {

  /** A map whose cell (i, j) is (i * 7 + j * 3 + salt) % 102 - 1: every value −1…100. */
  private static OccupancyMap map(int w, int h, double originX, double originY, int salt) {
    byte[] cells = new byte[w * h];
    for (int j = 0; j < h; j++) {
      for (int i = 0; i < w; i++) {
        cells[j * w + i] = (byte) ((i * 7 + j * 3 + salt) % 102 - 1);
      }
    }
    return new OccupancyMap(w, h, 0.05, originX, originY, cells);
  }

  @Test
  void equalMapsNeedNoPatches() {
    OccupancyMap m = map(70, 40, -1, 2, 0);
    MapChanges c = MapDiff.between("s", 1, m, 2, m);
    assertEquals(0, c.patches().size());
    assertArrayEquals(m.cells(), MapDiff.apply(m, c).cells());
  }

  @Test
  void oneChangedCellTravelsAsOneCell() {
    OccupancyMap base = map(70, 40, -1, 2, 0);
    byte[] cells = base.cells().clone();
    cells[33 * 70 + 65] = 100;
    OccupancyMap next = new OccupancyMap(70, 40, 0.05, -1, 2, cells);
    MapChanges c = MapDiff.between("s", 1, base, 2, next);
    assertEquals(1, c.patches().size());
    MapPatch p = c.patches().get(0);
    assertEquals(65, p.column());
    assertEquals(33, p.row());
    assertEquals(1, p.cells().length);
    assertArrayEquals(next.cells(), MapDiff.apply(base, c).cells());
  }

  @Test
  void aMapThatGrewOnEverySideIsTheBaseMovedPlusTheNewCells() {
    OccupancyMap base = map(50, 30, 0.0, 0.0, 5);
    // the new map reaches 10 cells further left and 3 further down, and is larger
    OccupancyMap next = map(75, 41, -0.5, -0.15, 9);
    MapChanges c = MapDiff.between("s", 4, base, 9, next);
    assertEquals(10, c.baseColumn());
    assertEquals(3, c.baseRow());
    OccupancyMap assembled = MapDiff.apply(base, c);
    assertArrayEquals(next.cells(), assembled.cells());
    assertEquals(next.originX(), assembled.originX());
    assertEquals(75, assembled.width());
  }

  @Test
  void aMapThatShrankDropsTheBaseCellsOutsideIt() {
    OccupancyMap base = map(80, 80, -2.0, -2.0, 1);
    OccupancyMap next = map(20, 10, 0.0, 0.0, 1);
    assertArrayEquals(next.cells(), MapDiff.apply(base, MapDiff.between("s", 1, base, 2, next)).cells());
  }

  @Test
  void anotherResolutionNeedsAWholeMap() {
    OccupancyMap base = map(10, 10, 0, 0, 0);
    OccupancyMap next = new OccupancyMap(10, 10, 0.1, 0, 0, base.cells());
    assertNull(MapDiff.between("s", 1, base, 2, next));
  }

  @Test
  void patchesStayInsideTheirTile() {
    OccupancyMap base = map(100, 100, 0, 0, 0);
    OccupancyMap next = map(100, 100, 0, 0, 1); // every cell changed
    MapChanges c = MapDiff.between("s", 1, base, 2, next);
    assertEquals(16, c.patches().size()); // ceil(100 / 32)^2
    for (MapPatch p : c.patches()) {
      assertEquals(p.column() / MapDiff.TILE, (p.column() + p.width() - 1) / MapDiff.TILE);
      assertEquals(p.row() / MapDiff.TILE, (p.row() + p.height() - 1) / MapDiff.TILE);
    }
    assertEquals(100 * 100, c.patchCells());
    assertArrayEquals(next.cells(), MapDiff.apply(base, c).cells());
  }
}
