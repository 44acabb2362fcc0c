package org.stormslam.cli;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.nio.file.Path;
import java.util.HashSet;
import java.util.Set;
import org.junit.jupiter.api.Test;

class GatewayReplayTest {

  @Test
  void sessionIdsAreReadableUniqueAndNotToBeGuessed() {
    Set<String> ids = new HashSet<>();
    for (int k = 0; k < 3; k++) {
      ids.add(GatewayReplay.sessionId(Path.of("/data/my bag.v2.bag")));
    }
    assertEquals(3, ids.size());
    for (String id : ids) {
      assertTrue(id.matches("my_bag_v2-\\d{8}T\\d{6}-[0-9a-f]{16}"), id);
    }
    // the longest stem still leaves the 64 random bits within the 64 characters allowed
    String longest = GatewayReplay.sessionId(Path.of("x".repeat(100) + ".clf"));
    assertTrue(longest.matches("x{28}-\\d{8}T\\d{6}-[0-9a-f]{16}") && longest.length() <= 64,
        longest);
  }
}
