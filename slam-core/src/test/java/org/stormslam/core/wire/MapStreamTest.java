package org.stormslam.core.wire;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertInstanceOf;
import static org.junit.jupiter.api.Assertions.assertNull;
import static org.junit.jupiter.api.Assertions.assertSame;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.Arrays;
import org.junit.jupiter.api.Test;
import org.stormslam.core.map.OccupancyMap;

class MapStreamTest {

  /** A 64×64 map, unknown but for the first {@code known} cells, which are free. */
  private static MapReply map(long step, int known) {
    byte[] cells = new byte[64 * 64];
    Arrays.fill(cells, OccupancyMap.UNKNOWN);
    Arrays.fill(cells, 0, known, OccupancyMap.FREE);
    return new MapReply("s", step, new OccupancyMap(64, 64, 0.05, 0, 0, cells));
  }

  @Test
  void withoutAcknowledgementsEveryMapGoesWhole() {
    MapStream stream = new MapStream("s");
    for (int step = 1; step <= 6; step++) {
      MapReply m = map(step, step);
      assertSame(m, stream.next(m));
    }
  }

  @Test
  void afterAnAcknowledgementTheNextMapIsTheChangesSinceIt() {
    MapStream stream = new MapStream("s");
    MapReply first = map(1, 10);
    stream.next(first);
    stream.next(map(2, 20)); // sent before the gateway acknowledged 1
    assertTrue(stream.acknowledge(new MapAck("s", 1, false)));
    MapReply third = map(3, 30);
    MapChanges c = assertInstanceOf(MapChanges.class, stream.next(third));
    assertEquals(1, c.baseStep());
    assertArrayEquals(third.map().cells(), MapDiff.apply(first.map(), c).cells());
  }

  @Test
  void anAcknowledgementOfAnUnknownOrOlderStepChangesNothing() {
    MapStream stream = new MapStream("s");
    stream.next(map(5, 10));
    assertFalse(stream.acknowledge(new MapAck("s", 4, false)));
    assertTrue(stream.acknowledge(new MapAck("s", 5, false)));
    stream.next(map(6, 11));
    assertFalse(stream.acknowledge(new MapAck("s", 5, false)));
    assertEquals(5, ((MapChanges) stream.next(map(7, 12))).baseStep());
  }

  @Test
  void aRequestForAWholeMapIsAnsweredWithTheNewestAndForgetsTheBase() {
    MapStream stream = new MapStream("s");
    stream.next(map(1, 10));
    stream.acknowledge(new MapAck("s", 1, false));
    MapReply second = map(2, 20);
    assertInstanceOf(MapChanges.class, stream.next(second));
    assertNull(stream.resend());
    stream.acknowledge(new MapAck("s", 2, true));
    assertSame(second, stream.resend());
    assertNull(stream.resend());
    MapReply third = map(3, 30);
    assertSame(third, stream.next(third));
  }

  @Test
  void onlyTheLastFewMapsCanBeAcknowledged() {
    MapStream stream = new MapStream("s");
    for (int step = 1; step <= MapStream.KEPT + 1; step++) {
      stream.next(map(step, step));
    }
    assertFalse(stream.acknowledge(new MapAck("s", 1, false)));
    assertTrue(stream.acknowledge(new MapAck("s", 2, false)));
  }

  @Test
  void changesLargerThanTheWholeMapAreNotSent() {
    MapStream stream = new MapStream("s");
    stream.next(map(1, 0));
    stream.acknowledge(new MapAck("s", 1, false));
    MapReply all = map(2, 64 * 64); // every cell changed: the patches plus headers outweigh it
    assertSame(all, stream.next(all));
  }
}
