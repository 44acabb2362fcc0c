package org.stormslam.topology.discovery;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.nio.file.Files;
import java.nio.file.Path;
import java.util.List;
import java.util.Map;
import java.util.Optional;
import org.apache.zookeeper.ZooDefs;
import org.apache.zookeeper.data.ACL;
import org.apache.zookeeper.data.Id;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.io.TempDir;

/** The registry's credentials come from the environment or a secret file, never shown. */
class ZkDigestTest {

  private static Optional<ZkDigest> from(Map<String, String> environment) {
    return ZkDigest.from(environment::get);
  }

  @Test
  void noCredentialsMeansAnOpenRegistry() {
    assertTrue(from(Map.of()).isEmpty());
    assertTrue(from(Map.of(ZkDigest.ENV, " ", ZkDigest.FILE_ENV, "")).isEmpty());
  }

  @Test
  void theAclIsTheOneTheGatewayGivesItsRecords() {
    ZkDigest d = from(Map.of(ZkDigest.ENV, "stormslam:t3st-only-s3cret")).orElseThrow();
    // kazoo.security.make_digest_acl_credential("stormslam", "t3st-only-s3cret")
    ACL theirs = new ACL(ZooDefs.Perms.ALL,
        new Id("digest", "stormslam:5LJJ2EK7y9YytfujSWXGNGSzwk0="));
    ACL anyoneReads = new ACL(ZooDefs.Perms.READ, ZooDefs.Ids.ANYONE_ID_UNSAFE);
    assertTrue(d.owns(List.of(anyoneReads, theirs)));
    assertFalse(d.owns(ZooDefs.Ids.OPEN_ACL_UNSAFE));
    assertFalse(d.owns(List.of(theirs)));
    assertEquals("stormslam", d.user());
    assertEquals("ZkDigest[user=stormslam]", d.toString());
  }

  @Test
  void credentialsFromASecretFileWithoutItsLineEnd(@TempDir Path dir) throws Exception {
    Path secret = Files.writeString(dir.resolve("zk-digest"), "robots:s3cr:et\n");
    ZkDigest d = from(Map.of(ZkDigest.FILE_ENV, secret.toString())).orElseThrow();
    assertTrue(d.owns(from(Map.of(ZkDigest.ENV, "robots:s3cr:et")).orElseThrow().acl()));
  }

  @Test
  void aMalformedValueIsRefusedWithoutShowingIt() {
    for (String value : List.of("no-colon-s3cret", ":s3cret", "robots:", "ro bots:s3cret",
        "robots:s3\ncret")) {
      IllegalStateException e = assertThrows(IllegalStateException.class,
          () -> from(Map.of(ZkDigest.ENV, value)), value);
      assertTrue(e.getMessage().startsWith(ZkDigest.ENV + " is not USER:PASSWORD"), e::getMessage);
      assertFalse(e.getMessage().contains("s3"), e::getMessage);
    }
  }

  @Test
  void anEmptyOrMissingFileOrBothSourcesAreRefused(@TempDir Path dir) throws Exception {
    Path empty = Files.writeString(dir.resolve("empty"), "\n");
    assertTrue(assertThrows(IllegalStateException.class,
        () -> from(Map.of(ZkDigest.FILE_ENV, empty.toString()))).getMessage().endsWith(
            "is empty: it must hold USER:PASSWORD"));
    assertEquals(ZkDigest.FILE_ENV + ": cannot read " + dir.resolve("missing")
        + ": NoSuchFileException", assertThrows(IllegalStateException.class,
            () -> from(Map.of(ZkDigest.FILE_ENV, dir.resolve("missing").toString())))
        .getMessage());
    assertEquals("both " + ZkDigest.ENV + " and " + ZkDigest.FILE_ENV + " are set: set one",
        assertThrows(IllegalStateException.class, () -> from(Map.of(ZkDigest.ENV, "a:b",
            ZkDigest.FILE_ENV, empty.toString()))).getMessage());
  }
}
