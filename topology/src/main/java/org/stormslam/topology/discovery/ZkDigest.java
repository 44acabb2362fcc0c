package org.stormslam.topology.discovery;

import java.io.IOException;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.security.NoSuchAlgorithmException;
import java.util.List;
import java.util.Optional;
import java.util.Set;
import java.util.function.UnaryOperator;
import org.apache.curator.framework.CuratorFrameworkFactory;
import org.apache.zookeeper.ZooDefs;
import org.apache.zookeeper.data.ACL;
import org.apache.zookeeper.data.Id;
import org.apache.zookeeper.server.auth.DigestAuthenticationProvider;

/**
 * The ZooKeeper digest credentials of the gateway registry (docs/gateway-protocol.md,
 * "Discovery"): {@code USER:PASSWORD} from environment variable {@value #ENV}, or from the file
 * that {@value #FILE_ENV} names (a mounted secret) — the gateway reads the same two. Never in
 * the topology configuration (Nimbus stores and logs that) and never logged: {@link #toString}
 * names the user only.
 */
public final class ZkDigest {

  public static final String ENV = "STORMSLAM_ZK_DIGEST";
  public static final String FILE_ENV = "STORMSLAM_ZK_DIGEST_FILE";

  private final String user;
  private final byte[] credentials;
  private final Set<ACL> acl;

  private ZkDigest(String user, String password) {
    this.user = user;
    String idPassword = user + ":" + password;
    this.credentials = idPassword.getBytes(StandardCharsets.UTF_8);
    try {
      this.acl = Set.of(
          new ACL(ZooDefs.Perms.ALL,
              new Id("digest", DigestAuthenticationProvider.generateDigest(idPassword))),
          new ACL(ZooDefs.Perms.READ, ZooDefs.Ids.ANYONE_ID_UNSAFE));
    } catch (NoSuchAlgorithmException e) {
      throw new IllegalStateException("this JVM has no SHA-1 for ZooKeeper's digest", e);
    }
  }

  /** The credentials this process's environment configures, if any. */
  public static Optional<ZkDigest> fromEnvironment() {
    return from(System::getenv);
  }

  /**
   * The credentials {@code environment} configures: none when both variables are unset or
   * blank. A malformed value, an unreadable file or both variables at once are an
   * IllegalStateException whose message does not show the value.
   */
  static Optional<ZkDigest> from(UnaryOperator<String> environment) {
    String value = blankToNull(environment.apply(ENV));
    String file = blankToNull(environment.apply(FILE_ENV));
    String source = ENV;
    if (value != null && file != null) {
      throw new IllegalStateException("both " + ENV + " and " + FILE_ENV + " are set: set one");
    }
    if (file != null) {
      try {
        value = Files.readString(Path.of(file)).replaceAll("^[\r\n]+|[\r\n]+$", "");
      } catch (IOException | RuntimeException e) {
        throw new IllegalStateException(FILE_ENV + ": cannot read " + file + ": "
            + e.getClass().getSimpleName());
      }
      source = FILE_ENV + " (" + file + ")";
      if (value.isBlank()) {
        throw new IllegalStateException(source + " is empty: it must hold USER:PASSWORD");
      }
    }
    if (value == null) {
      return Optional.empty();
    }
    int colon = value.indexOf(':');
    String user = colon < 0 ? "" : value.substring(0, colon);
    String password = colon < 0 ? "" : value.substring(colon + 1);
    if (user.isEmpty() || password.isEmpty() || user.chars().anyMatch(Character::isWhitespace)
        || password.indexOf('\n') >= 0) {
      throw new IllegalStateException(source + " is not USER:PASSWORD (a user name without"
          + " blanks or ':', a colon, a non-empty password on one line)");
    }
    return Optional.of(new ZkDigest(user, password));
  }

  private static String blankToNull(String s) {
    return s == null || s.isBlank() ? null : s;
  }

  public String user() {
    return user;
  }

  /** {@code builder} authenticating with these credentials (on every connection). */
  public CuratorFrameworkFactory.Builder authorize(CuratorFrameworkFactory.Builder builder) {
    return builder.authorization("digest", credentials.clone());
  }

  /**
   * The ACL the gateway gives its record and the record's parents: everything for these
   * credentials, reading for anyone.
   */
  public List<ACL> acl() {
    return List.copyOf(acl);
  }

  /** Whether {@code acl} (as an authenticated client reads it) is {@link #acl()}, in any order. */
  public boolean owns(List<ACL> acl) {
    return acl != null && acl.size() == this.acl.size() && this.acl.containsAll(acl);
  }

  @Override
  public String toString() {
    return "ZkDigest[user=" + user + "]";
  }
}
