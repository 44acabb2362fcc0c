package org.stormslam.topology.broker;

import java.nio.charset.StandardCharsets;
import java.security.SecureRandom;
import java.util.Base64;
import java.util.HashMap;
import java.util.Map;
import java.util.concurrent.atomic.AtomicReference;
import org.apache.qpid.server.SystemLauncher;
import org.apache.qpid.server.SystemLauncherListener;
import org.apache.qpid.server.model.Broker;
import org.apache.qpid.server.model.Port;
import org.apache.qpid.server.model.SystemConfig;
import org.apache.qpid.server.util.DataUrlUtils;

/**
 * An in-JVM AMQP 0-9-1 broker (Apache Qpid Broker-J) for the embedded default and the tests:
 * memory store, one port on 127.0.0.1 chosen by the OS, PLAIN authentication for one user whose
 * password is generated at start and known only to this object. The RabbitMQ Java client talks
 * to it unchanged (as long as no RabbitMQ-only {@code x-} arguments are used).
 *
 * <p>The initial configuration (model version 8.0) is handed over as a {@code data:} URL, so
 * the password is never written to disk.
 */
public final class EmbeddedBroker implements AutoCloseable {

  private static final String USER = "stormslam";

  private final SystemLauncher launcher;
  private final String password;
  private final int port;

  private EmbeddedBroker(SystemLauncher launcher, String password, int port) {
    this.launcher = launcher;
    this.password = password;
    this.port = port;
  }

  /** Starts a broker (about 1–2 s); {@link #close()} stops it. */
  public static EmbeddedBroker start() throws Exception {
    String password = randomPassword();
    AtomicReference<SystemConfig<?>> system = new AtomicReference<>();
    SystemLauncher launcher = new SystemLauncher(new SystemLauncherListener.DefaultSystemLauncherListener() {
      @Override
      public void onContainerResolve(SystemConfig<?> config) {
        system.set(config);
      }
    });
    org.apache.qpid.server.util.urlstreamhandler.data.Handler.register();
    Map<String, Object> attributes = new HashMap<>();
    attributes.put("type", "Memory");
    attributes.put(SystemConfig.INITIAL_CONFIGURATION_LOCATION,
        DataUrlUtils.getDataUrlForBytes(configuration(password).getBytes(StandardCharsets.UTF_8)));
    attributes.put(SystemConfig.STARTUP_LOGGED_TO_SYSTEM_OUT, false);
    launcher.startup(attributes);
    try {
      Broker<?> broker = (Broker<?>) system.get().getContainer(Broker.class);
      int bound = broker.getChildren(Port.class).stream()
          .filter(p -> "AMQP".equals(p.getName()))
          .mapToInt(Port::getBoundPort)
          .findFirst()
          .orElseThrow(() -> new IllegalStateException("the broker has no AMQP port"));
      if (bound <= 0) {
        throw new IllegalStateException("the broker's AMQP port is not bound");
      }
      return new EmbeddedBroker(launcher, password, bound);
    } catch (RuntimeException e) {
      launcher.shutdown();
      throw e;
    }
  }

  private static String randomPassword() {
    byte[] bytes = new byte[24];
    new SecureRandom().nextBytes(bytes);
    return Base64.getUrlEncoder().withoutPadding().encodeToString(bytes);
  }

  /**
   * Memory virtual host node (default), PLAIN provider allowed on the plain-TCP loopback port,
   * the name and default virtual-host aliases so that both "/" and "default" resolve.
   */
  private static String configuration(String password) {
    return """
        {
          "name": "stormslam-embedded",
          "modelVersion": "8.0",
          "authenticationproviders": [ {
            "name": "plain",
            "type": "Plain",
            "secureOnlyMechanisms": [],
            "users": [ { "name": "%s", "type": "managed", "password": "%s" } ]
          } ],
          "ports": [ {
            "name": "AMQP",
            "port": 0,
            "bindingAddress": "127.0.0.1",
            "protocols": [ "AMQP_0_9_1" ],
            "authenticationProvider": "plain",
            "virtualhostaliases": [
              { "name": "nameAlias", "type": "nameAlias" },
              { "name": "defaultAlias", "type": "defaultAlias" }
            ]
          } ],
          "virtualhostnodes": [ {
            "name": "default",
            "type": "Memory",
            "defaultVirtualHostNode": "true",
            "virtualHostInitialConfiguration": "{\\"type\\": \\"Memory\\"}"
          } ]
        }
        """.formatted(USER, password);
  }

  public int port() {
    return port;
  }

  /** The URL to connect with, credentials included (keep it out of logs). */
  public String amqpUrl() {
    return "amqp://" + USER + ":" + password + "@127.0.0.1:" + port + "/default";
  }

  @Override
  public void close() {
    launcher.shutdown();
  }
}
