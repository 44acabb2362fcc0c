package org.stormslam.core.map;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.HashSet;
import java.util.Set;
import org.junit.jupiter.api.Test;

class PatchIdsTest {

  @Test
  void idsCountUpWithinTheNamespace() {
    PatchIds ids = new PatchIds(0);
    assertEquals(0, ids.next());
    assertEquals(1, ids.next());
    assertEquals(2, ids.next());
    PatchIds three = new PatchIds(3);
    assertEquals(3L << 48, three.next());
    assertEquals((3L << 48) + 1, three.next());
    PatchIds last = new PatchIds(0xFFFF);
    assertEquals(0xFFFFL << 48, last.next());
  }

  @Test
  void namespacesNeverCollide() {
    Set<Long> seen = new HashSet<>();
    for (int ns : new int[] {0, 1, 2, 255, 256, 65535}) {
      PatchIds ids = new PatchIds(ns);
      for (int k = 0; k < 1000; k++) {
        long id = ids.next();
        assertEquals(ns, id >>> 48, "namespace of " + id);
        assertTrue(seen.add(id), "duplicate id " + id);
      }
    }
  }

  @Test
  void anAllocatorThatStartsAgainSkipsPastTheIdsItsEarlierSelfHandedOut() {
    PatchIds before = new PatchIds(2);
    long held = 0;
    for (int k = 0; k < 10; k++) {
      held = before.next();
    }
    PatchIds restarted = new PatchIds(2);
    restarted.skipPast(held);
    restarted.skipPast((3L << 48) + 500); // another namespace's: changes nothing
    restarted.skipPast(before.next() - 5); // lower than one seen already: changes nothing
    assertEquals(held + 1, restarted.next());
  }

  @Test
  void namespacesOutsideSixteenBitsAreRefused() {
    assertThrows(IllegalArgumentException.class, () -> new PatchIds(-1));
    assertThrows(IllegalArgumentException.class, () -> new PatchIds(65536));
  }
}
