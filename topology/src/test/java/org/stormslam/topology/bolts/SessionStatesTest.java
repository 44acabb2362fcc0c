package org.stormslam.topology.bolts;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertNull;
import static org.junit.jupiter.api.Assertions.assertSame;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.ArrayList;
import java.util.List;
import java.util.Map;
import org.junit.jupiter.api.Test;
import org.stormslam.topology.spout.LaserScanSpout;

class SessionStatesTest {

  private final List<String> closed = new ArrayList<>();

  private SessionStates<String> states(int maxSessions) {
    return new SessionStates<>(Map.of(LaserScanSpout.KEY_MAX_SESSIONS, maxSessions), "test",
        closed::add);
  }

  @Test
  void aSessionsStateIsKeptUntilItsEndAndClosedThen() {
    SessionStates<String> s = states(4);
    s.put("a", "state of a");
    s.put("b", "state of b");
    assertSame("state of a", s.get("a"));
    assertTrue(s.end("a"));
    assertEquals(List.of("state of a"), closed);
    assertNull(s.get("a"));
    assertFalse(s.end("a"), "ended once");
    assertEquals(List.of("state of b"), s.all());
  }

  @Test
  void aStateReplacedOrLostIsHandledAsSuch() {
    SessionStates<String> s = states(4);
    s.put("a", "first");
    s.put("a", "second");
    assertEquals(List.of("first"), closed, "the replaced state is closed");
    s.lose("a");
    assertEquals(List.of("first"), closed, "a lost state is not closed (a fault injection)");
    assertNull(s.get("a"));
  }

  @Test
  void pastTwiceTheSessionLimitTheStateUsedLongestAgoIsForgotten() {
    SessionStates<String> s = states(2);
    for (String id : List.of("a", "b", "c", "d")) {
      s.put(id, id);
    }
    s.get("a"); // used: b is now the one used longest ago
    s.put("e", "e");
    assertEquals(List.of("b"), closed);
    assertEquals(List.of("c", "d", "a", "e"), s.all());
    s.closeAll();
    assertEquals(List.of("b", "c", "d", "a", "e"), closed);
    assertEquals(List.of(), s.all());
  }
}
