package org.stormslam.core.map;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertNotSame;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import org.junit.jupiter.api.Test;

class PatchTest {

  @Test
  void occupiedMeansMoreThanTenPercentOfVisitsEndedInTheCell() {
    assertFalse(Patch.occupied(0, 0), "never visited: free (GMapping's -1)");
    assertFalse(Patch.occupied(0, 5));
    assertTrue(Patch.occupied(1, 1));
    assertTrue(Patch.occupied(1, 9));
    assertFalse(Patch.occupied(1, 10));
    assertFalse(Patch.occupied(3, 30));
    assertFalse(Patch.occupied(1, 11));
    assertTrue(Patch.occupied(4, 39));
    assertFalse(Patch.occupied(4, 41));
    // 10·hits does not overflow int arithmetic
    assertTrue(Patch.occupied(1_000_000_000, 1_000_000_001));
  }

  @Test
  void theStateFollowsHitsAndVisits() {
    Patch p = new Patch(7);
    int c = Patch.cellIndex(3, 4);
    p.addHit(c, 0, 0);
    assertTrue(p.isOccupied(c));
    for (int k = 0; k < 8; k++) {
      p.addVisit(c);
    }
    assertTrue(p.isOccupied(c), "1 hit in 9 visits");
    p.addVisit(c);
    assertFalse(p.isOccupied(c), "1 hit in 10 visits");
    p.addVisit(c);
    assertFalse(p.isOccupied(c), "1 hit in 11 visits");
    p.addHit(c, 0, 0);
    assertTrue(p.isOccupied(c), "2 hits in 12 visits");
    assertEquals(12, p.visits(c));
    assertEquals(2, p.hits(c));
    int other = Patch.cellIndex(0, 0);
    p.addVisit(other);
    assertFalse(p.isOccupied(other));
    assertEquals(1, p.visits(other));
    assertEquals(0, p.hits(other));
  }

  @Test
  void theMeanHitPointIsTheRunningMean() {
    Patch p = new Patch(1);
    int c = Patch.cellIndex(31, 31);
    p.addHit(c, 0.25f, -0.125f);
    p.addHit(c, -0.125f, 0.125f);
    p.addHit(c, 0.125f, 0.5f);
    assertEquals(0.25f / 3 - 0.125f / 3 + 0.125f / 3, p.meanX(c), 1e-7);
    assertEquals(0.5f / 3, p.meanY(c), 1e-7);
  }

  @Test
  void cellIndexIsTheLowFiveBitsOfEachCoordinate() {
    assertEquals(0, Patch.cellIndex(0, 0));
    assertEquals(31, Patch.cellIndex(31, 0));
    assertEquals(32, Patch.cellIndex(0, 1));
    assertEquals(Patch.CELLS - 1, Patch.cellIndex(-1, -1), "cell -1 is the last of patch -1");
    assertEquals(Patch.cellIndex(5, 6), Patch.cellIndex(5 + 32 * 7, 6 - 32 * 3));
  }

  @Test
  void ofRebuildsAFrozenPatchWithDerivedStates() {
    int[] visits = new int[Patch.CELLS];
    int[] hits = new int[Patch.CELLS];
    float[] mx = new float[Patch.CELLS];
    float[] my = new float[Patch.CELLS];
    visits[0] = 10;
    hits[0] = 1;
    visits[1] = 3;
    hits[1] = 3;
    mx[1] = 0.125f;
    my[1] = -0.25f;
    visits[2] = 4;
    Patch p = Patch.of(99, visits, hits, mx, my);
    assertTrue(p.frozen());
    assertEquals(99, p.id());
    assertFalse(p.isOccupied(0));
    assertTrue(p.isOccupied(1));
    assertFalse(p.isOccupied(2));
    assertFalse(p.isOccupied(3));
    assertEquals(0.125f, p.meanX(1));
    assertEquals(-0.25f, p.meanY(1));
    assertEquals(3, p.hits(1));
  }

  @Test
  void copiesOfTheRawArraysAreIndependent() {
    Patch p = new Patch(1);
    p.addHit(5, 0.125f, 0.25f);
    int[] v = p.visitsCopy();
    v[5] = 100;
    assertEquals(1, p.visits(5));
    assertEquals(0.125f, p.meanXCopy()[5]);
    assertEquals(0.25f, p.meanYCopy()[5]);
    assertEquals(1, p.hitsCopy()[5]);
    Patch copy = p.copy(2);
    assertEquals(2, copy.id());
    assertFalse(copy.frozen());
    copy.addHit(5, 0, 0);
    assertEquals(1, p.hits(5));
    assertEquals(2, copy.hits(5));
    assertNotSame(p.occupied, copy.occupied);
  }

  @Test
  void ofRejectsWrongSizesAndImpossibleCounts() {
    int n = Patch.CELLS;
    float[] f = new float[n];
    assertThrows(IllegalArgumentException.class,
        () -> Patch.of(1, new int[n - 1], new int[n], f, f));
    assertThrows(IllegalArgumentException.class,
        () -> Patch.of(1, new int[n], new int[n + 1], f, f));
    assertThrows(IllegalArgumentException.class,
        () -> Patch.of(1, new int[n], new int[n], new float[1], f));
    assertThrows(IllegalArgumentException.class,
        () -> Patch.of(1, new int[n], new int[n], f, new float[0]));
    int[] negative = new int[n];
    negative[17] = -1;
    assertThrows(IllegalArgumentException.class,
        () -> Patch.of(1, negative, new int[n], f, f));
    assertThrows(IllegalArgumentException.class,
        () -> Patch.of(1, new int[n], negative.clone(), f, f));
    int[] visits = new int[n];
    int[] hits = new int[n];
    visits[3] = 2;
    hits[3] = 3;
    IllegalArgumentException e = assertThrows(IllegalArgumentException.class,
        () -> Patch.of(8, visits, hits, f, f));
    assertTrue(e.getMessage().contains("cell 3"), e.getMessage());
  }

  @Test
  void aPatchOfHitsOnlyHoldsItsHitCellsAndNoVisitCounts() {
    Patch p = new Patch(3);
    for (int i = 0; i < Patch.SIZE; i++) { // a wall across the patch, hit twice
      p.addHit(Patch.cellIndex(i, 7), 0.01f * i, 0);
      p.addHit(Patch.cellIndex(i, 7), 0, 0.01f);
    }
    assertEquals(Patch.SIZE, p.hitCellCount());
    assertTrue(p.heapBytes() < 1024, p.heapBytes() + " bytes");
    Patch copy = p.copy(4);
    assertTrue(copy.heapBytes() < 1024, copy.heapBytes() + " bytes");
    for (int c = 0; c < Patch.CELLS; c++) {
      assertEquals(p.hits(c), p.visits(c));
      assertEquals(p.hits(c), copy.hits(c));
      assertEquals(p.meanX(c), copy.meanX(c));
      assertEquals(p.meanY(c), copy.meanY(c));
    }
    p.addVisit(Patch.cellIndex(0, 0)); // the published map's free space: visits of their own
    assertEquals(1, p.visits(Patch.cellIndex(0, 0)));
    assertEquals(2, p.visits(Patch.cellIndex(5, 7)));
    assertTrue(p.heapBytes() > 4 * Patch.CELLS);
  }

  @Test
  void hitCellsKeepTheirSlotsInCellOrderWhateverOrderTheyComeIn() {
    Patch p = new Patch(5);
    int[] cells = {1000, 3, 64, 63, 0, 1023, 500, 65, 127, 128};
    for (int k = 0; k < cells.length; k++) {
      p.addHit(cells[k], 0.001f * (k + 1), -0.001f * (k + 1));
    }
    for (int k = 0; k < cells.length; k++) {
      assertEquals(1, p.hits(cells[k]));
      assertEquals(0.001f * (k + 1), p.meanX(cells[k]));
      assertEquals(-0.001f * (k + 1), p.meanY(cells[k]));
      assertTrue(p.isOccupied(cells[k]));
    }
    assertEquals(0, p.hits(2));
    assertEquals(0f, p.meanX(2));
    Patch again = Patch.of(6, p.visitsCopy(), p.hitsCopy(), p.meanXCopy(), p.meanYCopy());
    for (int c = 0; c < Patch.CELLS; c++) {
      assertEquals(p.hits(c), again.hits(c));
      assertEquals(p.meanX(c), again.meanX(c));
      assertEquals(p.isOccupied(c), again.isOccupied(c));
    }
  }

  @Test
  void ofRejectsAMeanHitPointWithoutHits() {
    int n = Patch.CELLS;
    float[] mx = new float[n];
    mx[9] = 0.5f;
    IllegalArgumentException e = assertThrows(IllegalArgumentException.class,
        () -> Patch.of(2, new int[n], new int[n], mx, new float[n]));
    assertTrue(e.getMessage().contains("cell 9"), e.getMessage());
  }
}
