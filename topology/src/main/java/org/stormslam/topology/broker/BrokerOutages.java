package org.stormslam.topology.broker;

import com.codahale.metrics.Gauge;
import com.rabbitmq.client.Connection;
import com.rabbitmq.client.Recoverable;
import com.rabbitmq.client.RecoveryListener;
import com.rabbitmq.client.ShutdownSignalException;
import java.util.Collections;
import java.util.IdentityHashMap;
import java.util.Locale;
import java.util.Set;
import java.util.concurrent.atomic.AtomicLong;
import org.apache.storm.task.TopologyContext;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;

/**
 * The broker outages this JVM's stormslam connections went through: a connection the broker
 * closed (a restart, {@code rabbitmqctl stop_app}) reconnects by itself ({@link Amqp#factory})
 * and re-declares what it declared; this logs an outage once, when the first connection loses
 * the broker and when the first one is back, and counts the connections recovered. JVM-wide and
 * thread-safe (the client's recovery threads report here).
 */
public final class BrokerOutages {

  private static final Logger LOG = LoggerFactory.getLogger(BrokerOutages.class);

  private static final Set<Connection> RECOVERING =
      Collections.newSetFromMap(new IdentityHashMap<>());
  private static final AtomicLong RECONNECTS = new AtomicLong();
  /** When the outage under way began (a connection lost, none back yet); 0: none. */
  private static long outageStart;

  private BrokerOutages() {}

  /** Connections that reconnected after the broker closed them, since the JVM started. */
  public static long reconnects() {
    return RECONNECTS.get();
  }

  /**
   * Reports {@link #reconnects()} as the Storm metric {@code <component>.reconnects} (the count
   * of this worker JVM's connections, whichever component's).
   */
  public static void report(TopologyContext context) {
    context.registerGauge(context.getThisComponentId() + ".reconnects",
        (Gauge<Long>) BrokerOutages::reconnects);
  }

  /**
   * Whether {@code connection} lost the broker and is reconnecting now — also in the moment
   * between the broker's close and the client's telling its listeners.
   */
  public static boolean recovering(Connection connection) {
    synchronized (RECOVERING) {
      if (RECOVERING.contains(connection)) {
        return true;
      }
    }
    ShutdownSignalException reason = connection.getCloseReason();
    return !connection.isOpen() && reason != null && !reason.isInitiatedByApplication()
        && connection instanceof Recoverable;
  }

  /** Has {@code connection} (a recovering one, from {@link Amqp#factory}) report here. */
  static void watch(Connection connection, String name) {
    if (!(connection instanceof Recoverable r)) {
      return;
    }
    // lost as soon as it is closed (the client waits its first delay before it says it recovers)
    connection.addShutdownListener(cause -> {
      if (cause.isInitiatedByApplication()) {
        closed(connection);
      } else {
        lost(connection, name, cause);
      }
    });
    r.addRecoveryListener(new RecoveryListener() {
      @Override
      public void handleRecoveryStarted(Recoverable recoverable) {
        // counted from the shutdown
      }

      @Override
      public void handleRecovery(Recoverable recoverable) {
        back(connection, name);
      }
    });
  }

  private static void lost(Connection connection, String name, ShutdownSignalException cause) {
    synchronized (RECOVERING) {
      if (outageStart == 0) {
        outageStart = System.nanoTime();
        LOG.warn("lost the broker ({} closed first: {}): reconnecting every connection, with"
            + " backoff up to {} ms, and declaring their queues again", name,
            Amqp.describe(cause),
            Amqp.RECONNECT_DELAYS_MS.get(Amqp.RECONNECT_DELAYS_MS.size() - 1));
      }
      RECOVERING.add(connection);
    }
  }

  /** {@code connection} was closed by its owner: it no longer counts as reconnecting. */
  static void closed(Connection connection) {
    synchronized (RECOVERING) {
      RECOVERING.remove(connection);
    }
  }

  private static void back(Connection connection, String name) {
    RECONNECTS.incrementAndGet();
    synchronized (RECOVERING) {
      RECOVERING.remove(connection);
      if (outageStart != 0) {
        LOG.warn(String.format(Locale.ROOT, "the broker is back after %.1f s: %s reconnected"
            + " (and %d more reconnecting)", (System.nanoTime() - outageStart) / 1e9, name,
            RECOVERING.size()));
        outageStart = 0;
      }
    }
  }
}
