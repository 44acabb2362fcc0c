package org.stormslam.core.map;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertNotEquals;
import static org.junit.jupiter.api.Assertions.assertNotNull;
import static org.junit.jupiter.api.Assertions.assertNotSame;
import static org.junit.jupiter.api.Assertions.assertNull;
import static org.junit.jupiter.api.Assertions.assertSame;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.List;
import org.junit.jupiter.api.Test;
import org.stormslam.core.map.PatchedGrid.PlacedPatch;

/** Cells of 0.5 m (binary-exact) unless stated; patches of 32 cells = 16 m. */
class PatchedGridTest {

  private static final double D = 0.5;

  private static PatchedGrid grid() {
    return new PatchedGrid(D, -5, -5, 5, 5);
  }

  /** A hit at the centre of cell (i, j) plus (dx, dy). */
  private static void hit(PatchedGrid g, int i, int j, double dx, double dy, PatchIds ids) {
    g.addHit(i, j, g.cellCentre(i) + dx, g.cellCentre(j) + dy, ids);
  }

  private static void visit(PatchedGrid g, int i, int j, PatchIds ids) {
    g.patchForWrite(i, j, ids).addVisit(Patch.cellIndex(i, j));
  }

  @Test
  void cellOfIsFloorAlsoForNegativeCoordinates() {
    PatchedGrid g = grid();
    assertEquals(0, g.cellOf(0));
    assertEquals(0, g.cellOf(0.49));
    assertEquals(1, g.cellOf(0.5));
    assertEquals(-1, g.cellOf(-0.01));
    assertEquals(-1, g.cellOf(-0.5));
    assertEquals(-2, g.cellOf(-0.51));
    assertEquals(-3, g.cellOf(-1.25));
    assertEquals(200, g.cellOf(100.2));
    assertEquals(-201, g.cellOf(-100.2));
    PatchedGrid fine = new PatchedGrid(0.05, -1, -1, 1, 1);
    assertEquals(-1, fine.cellOf(-0.001));
    assertEquals(-20, fine.cellOf(-0.99));
    assertEquals(19, fine.cellOf(0.99));
  }

  @Test
  void cellCentreIsTheMiddleOfTheCell() {
    PatchedGrid g = grid();
    assertEquals(0.25, g.cellCentre(0));
    assertEquals(-0.25, g.cellCentre(-1));
    assertEquals(-1.75, g.cellCentre(-4));
    for (int i = -70; i < 70; i++) {
      assertEquals(i, g.cellOf(g.cellCentre(i)));
    }
  }

  @Test
  void theLatticeHasCellMinusOneInPatchMinusOne() {
    assertEquals(0, PatchedGrid.patchOf(0));
    assertEquals(0, PatchedGrid.patchOf(31));
    assertEquals(1, PatchedGrid.patchOf(32));
    assertEquals(-1, PatchedGrid.patchOf(-1));
    assertEquals(-1, PatchedGrid.patchOf(-32));
    assertEquals(-2, PatchedGrid.patchOf(-33));
    PatchedGrid g = grid();
    PatchIds ids = new PatchIds(0);
    hit(g, -1, -1, 0, 0, ids);
    hit(g, -32, 0, 0, 0, ids);
    assertSame(g.patchAt(-1, -1), g.patchAt(-32, -32), "one patch holds cells -32..-1");
    assertNotEquals(g.patchAt(-1, -1), g.patchAt(0, 0));
    assertNull(g.patchAt(0, 0), "nothing written there");
    assertNotNull(g.patchAt(-32, 31));
    assertSame(g.patchAt(-32, 0), g.patchAt(-1, 31));
  }

  @Test
  void unknownCellsReadAsFreeToTheMatcher() {
    PatchedGrid g = grid();
    assertFalse(g.occupied(3, 3));
    assertFalse(g.occupied(100_000, -100_000), "far outside the window");
    PatchIds ids = new PatchIds(0);
    hit(g, 3, 3, 0, 0, ids);
    assertTrue(g.occupied(3, 3));
    assertFalse(g.occupied(4, 3), "allocated patch, never visited");
    for (int k = 0; k < 9; k++) {
      visit(g, 3, 3, ids);
    }
    assertFalse(g.occupied(3, 3));
    visit(g, 3, 3, ids);
    assertFalse(g.occupied(3, 3));
  }

  @Test
  void addHitRecordsTheOffsetFromTheCellCentre() {
    PatchedGrid g = grid();
    PatchIds ids = new PatchIds(0);
    g.addHit(-3, 2, -1.375, 1.0625, ids); // centre (-1.25, 1.25)
    Patch p = g.patchAt(-3, 2);
    int c = Patch.cellIndex(-3, 2);
    assertEquals(-0.125f, p.meanX(c));
    assertEquals(-0.1875f, p.meanY(c));
    assertEquals(1, p.visits(c));
    assertEquals(1, p.hits(c));
  }

  @Test
  void sharingIsCopyOnWriteInBothDirections() {
    PatchedGrid a = grid();
    PatchIds ids = new PatchIds(0);
    hit(a, 1, 1, 0, 0, ids); // patch (0, 0)
    hit(a, -1, -1, 0, 0, ids); // patch (-1, -1)
    hit(a, 40, 1, 0, 0, ids); // patch (1, 0)
    Patch p00 = a.patchAt(1, 1);
    Patch pmm = a.patchAt(-1, -1);
    Patch p10 = a.patchAt(40, 1);
    PatchedGrid b = a.share();
    assertTrue(p00.frozen() && pmm.frozen() && p10.frozen());
    assertSame(p00, b.patchAt(1, 1));

    hit(b, 2, 2, 0, 0, ids); // into the copy, patch (0, 0)
    Patch b00 = b.patchAt(2, 2);
    assertNotSame(p00, b00);
    assertNotEquals(p00.id(), b00.id());
    assertTrue(b.occupied(2, 2));
    assertTrue(b.occupied(1, 1), "the copy keeps the shared content");
    assertFalse(a.occupied(2, 2), "the original is unchanged");
    assertEquals(0, a.patchAt(2, 2).visits(Patch.cellIndex(2, 2)));
    assertSame(p00, a.patchAt(1, 1));
    assertSame(pmm, b.patchAt(-1, -1), "untouched patches stay shared");
    assertSame(p10, b.patchAt(40, 1));

    hit(a, -2, -2, 0, 0, ids); // into the original, patch (-1, -1)
    Patch amm = a.patchAt(-2, -2);
    assertNotSame(pmm, amm);
    assertNotEquals(pmm.id(), amm.id());
    assertFalse(b.occupied(-2, -2), "the copy is unchanged");
    assertSame(pmm, b.patchAt(-1, -1));
    assertEquals(1, pmm.visits(Patch.cellIndex(-1, -1)));
    assertEquals(0, pmm.visits(Patch.cellIndex(-2, -2)));

    // a second write into the now-private copy writes in place, without a new id
    long id = b00.id();
    hit(b, 3, 3, 0, 0, ids);
    assertSame(b00, b.patchAt(3, 3));
    assertEquals(id, b.patchAt(3, 3).id());
  }

  private static void assertAllPatchesSame(PatchedGrid a, PatchedGrid b, int lo, int hi) {
    for (int j = lo; j <= hi; j += Patch.SIZE) {
      for (int i = lo; i <= hi; i += Patch.SIZE) {
        assertSame(a.patchAt(i, j), b.patchAt(i, j), "patch of cell " + i + "," + j);
      }
    }
  }

  @Test
  void growingTheWindowKeepsTheContent() {
    PatchedGrid g = new PatchedGrid(D, 0, 0, 1, 1); // one patch
    PatchIds ids = new PatchIds(0);
    hit(g, 5, 6, 0.125, 0, ids);
    Patch first = g.patchAt(5, 6);
    hit(g, 1000, 7, 0, 0, ids); // 500 m east
    hit(g, -3000, -2000, 0, 0, ids); // far south-west
    hit(g, 10, 9000, 0, 0, ids); // far north
    assertSame(first, g.patchAt(5, 6));
    assertTrue(g.occupied(5, 6));
    assertEquals(0.125f, first.meanX(Patch.cellIndex(5, 6)));
    assertTrue(g.occupied(1000, 7));
    assertTrue(g.occupied(-3000, -2000));
    assertTrue(g.occupied(10, 9000));
    assertEquals(4, g.export().size());
  }

  @Test
  void placedPatchesListsWhatExportWouldWithoutFreezing() {
    PatchedGrid g = grid();
    PatchIds ids = new PatchIds(2);
    hit(g, 1, 2, 0, 0, ids);
    hit(g, 100, 2, 0, 0, ids);
    List<PlacedPatch> looked = g.placedPatches();
    assertEquals(2, looked.size());
    for (PlacedPatch pp : looked) {
      assertFalse(pp.patch().frozen(), "looking does not freeze");
    }
    assertArrayEquals(looked.stream().mapToLong(pp -> pp.patch().id()).toArray(), g.patchIds());
    List<PlacedPatch> exported = g.export();
    for (int k = 0; k < looked.size(); k++) {
      assertSame(looked.get(k).patch(), exported.get(k).patch());
      assertEquals(looked.get(k).pi(), exported.get(k).pi());
      assertEquals(looked.get(k).pj(), exported.get(k).pj());
    }
  }

  @Test
  void exportAndFromPatchesRoundTrip() {
    PatchedGrid g = grid();
    PatchIds ids = new PatchIds(5);
    hit(g, 1, 2, 0.125, -0.0625, ids);
    hit(g, 1, 2, 0.0625, 0.0625, ids);
    visit(g, 0, 2, ids);
    hit(g, -40, 70, -0.25, 0.25, ids); // outside the initial window: grows
    hit(g, 33, -1, 0, 0, ids);
    List<PlacedPatch> exported = g.export();
    assertEquals(3, exported.size());
    for (int k = 1; k < exported.size(); k++) {
      PlacedPatch p = exported.get(k - 1);
      PlacedPatch q = exported.get(k);
      assertTrue(p.pj() < q.pj() || (p.pj() == q.pj() && p.pi() < q.pi()), "order by pj, pi");
    }
    for (PlacedPatch pp : exported) {
      assertTrue(pp.patch().frozen(), "exported patches are frozen");
    }
    // the receiver rebuilds from copies of the raw arrays, as a wire decoder would
    List<PlacedPatch> received = exported.stream()
        .map(pp -> new PlacedPatch(pp.pi(), pp.pj(), Patch.of(pp.patch().id(),
            pp.patch().visitsCopy(), pp.patch().hitsCopy(), pp.patch().meanXCopy(),
            pp.patch().meanYCopy())))
        .toList();
    PatchedGrid r = PatchedGrid.fromPatches(D, -5, -5, 5, 5, received);
    for (PlacedPatch pp : exported) {
      Patch a = pp.patch();
      Patch b = r.patchAt(pp.pi() * Patch.SIZE, pp.pj() * Patch.SIZE);
      assertEquals(a.id(), b.id());
      assertArrayEquals(a.visitsCopy(), b.visitsCopy());
      assertArrayEquals(a.hitsCopy(), b.hitsCopy());
      assertArrayEquals(a.meanXCopy(), b.meanXCopy());
      assertArrayEquals(a.meanYCopy(), b.meanYCopy());
      for (int c = 0; c < Patch.CELLS; c++) {
        assertEquals(a.isOccupied(c), b.isOccupied(c));
      }
    }
    assertArrayEquals(g.render(0.25).cells(), r.render(0.25).cells());
    assertFalse(r.occupied(500, 500));

    // the rebuilt grid writes into copies: the received patches keep their content
    Patch received12 = r.patchAt(1, 2);
    hit(r, 1, 2, 0, 0, new PatchIds(6));
    assertNotEquals(received12.id(), r.patchAt(1, 2).id());
    assertEquals(2, received12.hits(Patch.cellIndex(1, 2)));
    assertEquals(3, r.patchAt(1, 2).hits(Patch.cellIndex(1, 2)));
  }

  @Test
  void fromPatchesSharesTheGivenPatches() {
    PatchedGrid g = grid();
    PatchIds ids = new PatchIds(0);
    hit(g, 1, 1, 0, 0, ids);
    List<PlacedPatch> exported = g.export();
    PatchedGrid r = PatchedGrid.fromPatches(D, -5, -5, 5, 5, exported);
    assertSame(g.patchAt(1, 1), r.patchAt(1, 1));
    hit(g, 1, 1, 0, 0, ids); // the exporter now writes into a copy
    assertEquals(1, r.patchAt(1, 1).hits(Patch.cellIndex(1, 1)));
    assertEquals(2, g.patchAt(1, 1).hits(Patch.cellIndex(1, 1)));
  }

  @Test
  void renderUsesRosConventions() {
    PatchedGrid g = grid();
    PatchIds ids = new PatchIds(0);
    // patch (-1, 1): cell (-1, 40)
    hit(g, -1, 40, 0, 0, ids); // 1/1: occupied
    // patch (0, 0)
    hit(g, 5, 5, 0, 0, ids);
    visit(g, 5, 5, ids); // 1/2 > 0.25: occupied
    hit(g, 6, 5, 0, 0, ids);
    for (int k = 0; k < 3; k++) {
      visit(g, 6, 5, ids); // 1/4 = 0.25, not above: free
    }
    visit(g, 7, 5, ids); // visited, no hit: free
    hit(g, 8, 5, 0, 0, ids);
    for (int k = 0; k < 9; k++) {
      visit(g, 8, 5, ids); // 1/10: free (though at the matcher's threshold)
    }
    OccupancyMap m = g.render(0.25);
    // bounding box of the allocated patches: pi -1..0, pj 0..1
    assertEquals(64, m.width());
    assertEquals(64, m.height());
    assertEquals(D, m.resolution());
    assertEquals(-16.0, m.originX());
    assertEquals(0.0, m.originY());
    // global cell (i, j) is map cell (i + 32, j): row 0 at the bottom
    assertEquals(OccupancyMap.OCCUPIED, m.cell(31, 40));
    assertEquals(OccupancyMap.OCCUPIED, m.cell(37, 5));
    assertEquals(OccupancyMap.FREE, m.cell(38, 5));
    assertEquals(OccupancyMap.FREE, m.cell(39, 5));
    assertEquals(OccupancyMap.FREE, m.cell(40, 5));
    assertEquals(OccupancyMap.UNKNOWN, m.cell(41, 5), "allocated, never visited");
    assertEquals(OccupancyMap.UNKNOWN, m.cell(5, 5), "patch (-1, 0) is not allocated");
    assertEquals(OccupancyMap.UNKNOWN, m.cell(40, 40), "patch (0, 1) is not allocated");
    assertEquals(OccupancyMap.OCCUPIED, m.cells()[40 * 64 + 31]);
    long occupied = 0;
    for (byte b : m.cells()) {
      occupied += b == OccupancyMap.OCCUPIED ? 1 : 0;
    }
    assertEquals(2, occupied);
    // a lower occ_thresh makes the 1/4 and 1/10 cells occupied
    OccupancyMap low = g.render(0.05);
    assertEquals(OccupancyMap.OCCUPIED, low.cell(38, 5));
    assertEquals(OccupancyMap.OCCUPIED, low.cell(40, 5));
    assertEquals(OccupancyMap.FREE, low.cell(39, 5));
  }

  @Test
  void anEmptyGridRendersAnEmptyMap() {
    OccupancyMap m = grid().render(0.25);
    assertEquals(0, m.width());
    assertEquals(0, m.height());
    assertEquals(0, m.cells().length);
  }

  /**
   * The same arrangement around cell (gi, gj), query point = centre of (gi, gj) + (0.125, 0);
   * (gi, gj) itself is empty:
   * <ul>
   *   <li>(gi−1, gj) occupied at +(0.125, 0.125): d² = 0.5² + 0.125² = 0.265625;
   *   <li>(gi+1, gj+1) occupied at +(−0.125, −0.125): d² = 0.25² + 0.375² = 0.203125 — the
   *       answer;
   *   <li>(gi+1, gj−1) at the threshold (1 hit, 10 visits) at +(−0.1875, 0.1875):
   *       d² = 0.1875² + 0.3125² = 0.1328125, but not occupied;
   *   <li>(gi−2, gj−2) occupied at +(0, 0): outside the 3×3 window.
   * </ul>
   */
  private static double arrangementAt(int gi, int gj, int kernel) {
    PatchedGrid g = grid();
    PatchIds ids = new PatchIds(0);
    hit(g, gi - 1, gj, 0.125, 0.125, ids);
    hit(g, gi + 1, gj + 1, -0.125, -0.125, ids);
    hit(g, gi + 1, gj - 1, -0.1875, 0.1875, ids);
    for (int k = 0; k < 9; k++) {
      visit(g, gi + 1, gj - 1, ids);
    }
    hit(g, gi - 2, gj - 2, 0, 0, ids);
    double px = g.cellCentre(gi) + 0.125;
    double py = g.cellCentre(gj);
    return nearestHit(g, px, py, kernel);
  }

  /**
   * The scan matcher's correspondence from {@link PatchedGrid#occupiedNeighbours}: the smallest
   * squared distance from (px, py) to a candidate, computed as the matcher computes it.
   */
  static double nearestHit(PatchedGrid g, double px, double py, int kernel) {
    double[] out = new double[4 * (2 * kernel + 1) * (2 * kernel + 1)];
    int n = g.occupiedNeighbours(g.cellOf(px), g.cellOf(py), kernel, out, 0);
    double best = Double.POSITIVE_INFINITY;
    for (int k = 0; k < n; k++) {
      double mx = px - out[4 * k] - out[4 * k + 1];
      double my = py - out[4 * k + 2] - out[4 * k + 3];
      best = Math.min(best, mx * mx + my * my);
    }
    return best;
  }

  @Test
  void theCandidatesGiveTheNearestMeanHitPointOfAnOccupiedCellInTheWindow() {
    assertEquals(0.203125, arrangementAt(16, 16, 1), 0);
    assertEquals(0.203125, arrangementAt(-16, 48, 1), 0);
    assertEquals(Double.POSITIVE_INFINITY, arrangementAt(16, 16, 0),
        "a 1×1 window holds only the empty cell");
    // a 5×5 window also reaches (gi−2, gj−2): d² = 1.125² + 1² = 2.265625, farther
    assertEquals(0.203125, arrangementAt(16, 16, 2), 0);
  }

  @Test
  void aWindowAcrossPatchBordersFindsWhatTheSameArrangementInsideOnePatchFinds() {
    double fast = arrangementAt(16, 16, 1); // window well inside patch (0, 0)
    assertEquals(fast, arrangementAt(32, 32, 1), 0); // the window straddles four patches
    assertEquals(fast, arrangementAt(0, 0, 1), 0);
    assertEquals(fast, arrangementAt(31, 16, 1), 0); // window crosses pi 0 → 1
    assertEquals(fast, arrangementAt(16, 1, 1), 0); // the arrangement reaches pj −1
    assertEquals(arrangementAt(16, 16, 0), arrangementAt(32, 32, 0));
    assertEquals(arrangementAt(16, 16, 2), arrangementAt(33, 33, 2), 0);
  }

  @Test
  void aWindowInAnUnallocatedPatchHasNoCandidates() {
    PatchedGrid g = grid();
    assertEquals(0, g.occupiedNeighbours(g.cellOf(8.25), g.cellOf(8.25), 1, new double[36], 0));
    assertEquals(Double.POSITIVE_INFINITY, nearestHit(g, 0.25, 0.25, 1));
  }

  /** The definition the candidates implement: every cell of the window looked at on its own. */
  private static double nearestHitCellByCell(PatchedGrid g, double px, double py, int kernel) {
    int gi = g.cellOf(px);
    int gj = g.cellOf(py);
    double best = Double.POSITIVE_INFINITY;
    for (int j = gj - kernel; j <= gj + kernel; j++) {
      for (int i = gi - kernel; i <= gi + kernel; i++) {
        Patch p = g.patchAt(i, j);
        int c = Patch.cellIndex(i, j);
        if (p != null && p.isOccupied(c)) {
          double mx = px - g.cellCentre(i) - p.meanX(c);
          double my = py - g.cellCentre(j) - p.meanY(c);
          best = Math.min(best, mx * mx + my * my);
        }
      }
    }
    return best;
  }

  @Test
  void theCandidatesGiveTheCellByCellNearestHitBitForBitAlsoAcrossPatchBorders() {
    PatchedGrid g = new PatchedGrid(0.05, -2, -2, 2, 2);
    PatchIds ids = new PatchIds(0);
    java.util.Random random = new java.util.Random(15);
    for (int k = 0; k < 4000; k++) { // hits scattered over 2 × 2 patches and their borders
      double x = -1.6 + 3.2 * random.nextDouble();
      double y = -1.6 + 3.2 * random.nextDouble();
      g.addHit(g.cellOf(x), g.cellOf(y), x, y, ids);
    }
    int acrossBorders = 0;
    for (int k = 0; k < 20000; k++) {
      double px = -1.7 + 3.4 * random.nextDouble();
      double py = -1.7 + 3.4 * random.nextDouble();
      int kernel = k % 3;
      int li = g.cellOf(px) & Patch.MASK;
      int lj = g.cellOf(py) & Patch.MASK;
      acrossBorders += li < kernel || lj < kernel || li + kernel > Patch.MASK
          || lj + kernel > Patch.MASK ? 1 : 0;
      assertEquals(Double.doubleToRawLongBits(nearestHitCellByCell(g, px, py, kernel)),
          Double.doubleToRawLongBits(nearestHit(g, px, py, kernel)),
          "at (" + px + ", " + py + "), kernel " + kernel);
    }
    assertTrue(acrossBorders > 1000, acrossBorders + " windows across patch borders");
  }
}
