package org.stormslam.topology.kryo;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import com.esotericsoftware.kryo.Kryo;
import java.util.ArrayList;
import java.util.HashMap;
import java.util.List;
import java.util.Map;
import org.junit.jupiter.api.Test;
import org.stormslam.core.map.OccupancyMap;
import org.stormslam.core.map.PatchIds;
import org.stormslam.core.map.PatchedGrid;
import org.stormslam.core.map.PatchedGrid.PlacedPatch;
import org.stormslam.topology.messages.MapTransferMessage;

/**
 * A particle's map moves to a task that already holds part of it (a common ancestor's patches):
 * only the missing patches travel, and the grid rebuilt there is the source's.
 */
class MapTransferRoundTripTest {

  private static final double DELTA = 0.05;

  private final Kryo kryo = SlamKryo.create();

  /** Hits on a 3 m circle: about a dozen patches, each sparse like a real map's. */
  private static PatchedGrid ringMap() {
    PatchedGrid grid = new PatchedGrid(DELTA, -4, -4, 4, 4);
    PatchIds ids = new PatchIds(1);
    for (int k = 0; k < 2000; k++) {
      double a = 2 * Math.PI * k / 2000;
      double x = 3 * Math.cos(a);
      double y = 3 * Math.sin(a);
      grid.addHit(grid.cellOf(x), grid.cellOf(y), x, y, ids);
    }
    return grid;
  }

  @Test
  void theRebuiltGridIsTheSource() {
    PatchedGrid source = ringMap();
    List<PlacedPatch> all = source.export();
    assertTrue(all.size() >= 8, "a map of several patches");
    // the destination already holds every other patch
    Map<Long, PlacedPatch> held = new HashMap<>();
    for (int k = 0; k < all.size(); k += 2) {
      held.put(all.get(k).patch().id(), all.get(k));
    }
    List<PlacedPatch> missing =
        all.stream().filter(p -> !held.containsKey(p.patch().id())).toList();
    long[] ids = all.stream().mapToLong(p -> p.patch().id()).toArray();

    byte[] bytes = SlamKryo.encode(kryo, new MapTransferMessage("s", 4, 1, 17, missing, ids));
    MapTransferMessage received = SlamKryo.decode(kryo, bytes, MapTransferMessage.class);

    Map<Long, PlacedPatch> available = new HashMap<>(held);
    received.patchesNotAlreadyThere().forEach(p -> available.put(p.patch().id(), p));
    List<PlacedPatch> rebuiltPatches = new ArrayList<>();
    for (long id : received.allPatchIds()) {
      rebuiltPatches.add(available.get(id));
    }
    PatchedGrid rebuilt = PatchedGrid.fromPatches(DELTA, -4, -4, 4, 4, rebuiltPatches);

    OccupancyMap expected = source.render(0.25);
    OccupancyMap actual = rebuilt.render(0.25);
    assertEquals(expected.width(), actual.width());
    assertEquals(expected.height(), actual.height());
    assertEquals(expected.originX(), actual.originX());
    assertArrayEquals(expected.cells(), actual.cells());
    // the scan matcher's view: the same correspondence candidates, mean hit points included
    int gi = source.cellOf(2.97);
    int gj = source.cellOf(0.31);
    double[] seen = new double[100];
    double[] seenRebuilt = new double[100];
    int n = source.occupiedNeighbours(gi, gj, 2, seen, 0);
    assertTrue(n > 0, "the query sees hits");
    assertEquals(n, rebuilt.occupiedNeighbours(gi, gj, 2, seenRebuilt, 0));
    assertArrayEquals(seen, seenRebuilt);

    // sparse patches travel compactly: well under the 16 KB of a patch's arrays
    assertTrue(bytes.length < missing.size() * 4096,
        bytes.length + " bytes for " + missing.size() + " patches");
  }
}
