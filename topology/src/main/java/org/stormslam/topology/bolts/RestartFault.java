package org.stormslam.topology.bolts;

import java.util.Map;

/**
 * Fault injection, for tests and drills: {@code stormslam.fault.restart = "P:S[,P:S…]"} makes
 * participant P ({@code dispatcher}, {@code resampler}, {@code mapbuilder} or
 * {@code scanmatcher-T}) lose its state of the session once, when it first sees step S or a
 * later one — as a worker JVM that was killed and restarted would, but in one JVM (LocalCluster).
 */
public final class RestartFault {

  public static final String KEY = "stormslam.fault.restart";

  private long at;

  private RestartFault(long at) {
    this.at = at;
  }

  /** The fault planned for {@code participant}, or one that never happens. */
  static RestartFault of(Map<String, Object> conf, String participant) {
    if (conf.get(KEY) instanceof String plan) {
      for (String item : plan.split(",")) {
        int colon = item.lastIndexOf(':');
        if (colon > 0 && item.substring(0, colon).trim().equals(participant)) {
          return new RestartFault(Long.parseLong(item.substring(colon + 1).trim()));
        }
      }
    }
    return new RestartFault(-1);
  }

  /** Whether the state is to be lost now, at step {@code step} (true once). */
  boolean due(long step) {
    if (at >= 0 && step >= at) {
      at = -1;
      return true;
    }
    return false;
  }
}
