package org.stormslam.topology.transport;

import java.util.LinkedHashMap;
import java.util.Map;

/**
 * What a {@link FaultInjectingTransport} does to the messages it sends, each fault with its
 * probability per message: {@code drop} loses it, {@code duplicate} sends it twice,
 * {@code delay} holds it for {@code delayMs} (later messages overtake it), {@code reorder}
 * holds it until the next message to the same destination has gone. Written as
 * {@code seed=7,drop=0.05,duplicate=0.1,delay=0.1,delayMs=30,reorder=0.1} (the topology setting
 * {@code stormslam.transport.faults}); absent keys are 0.
 */
public record FaultPlan(
    long seed, double drop, double duplicate, double delay, long delayMs, double reorder) {

  public FaultPlan {
    for (double p : new double[] {drop, duplicate, delay, reorder}) {
      if (!(p >= 0 && p <= 1)) {
        throw new IllegalArgumentException("a fault probability must be in [0, 1]: " + p);
      }
    }
    if (delayMs < 0 || delayMs > 60_000) {
      throw new IllegalArgumentException("delayMs must be in [0, 60000]: " + delayMs);
    }
  }

  public static FaultPlan parse(String spec) {
    Map<String, String> kv = new LinkedHashMap<>();
    for (String part : spec.split(",")) {
      if (part.isBlank()) {
        continue;
      }
      String[] p = part.split("=", 2);
      if (p.length != 2) {
        throw new IllegalArgumentException("fault plan: '" + part + "' is not key=value");
      }
      kv.put(p[0].strip(), p[1].strip());
    }
    try {
      FaultPlan plan = new FaultPlan(
          Long.parseLong(kv.getOrDefault("seed", "0")),
          Double.parseDouble(kv.getOrDefault("drop", "0")),
          Double.parseDouble(kv.getOrDefault("duplicate", "0")),
          Double.parseDouble(kv.getOrDefault("delay", "0")),
          Long.parseLong(kv.getOrDefault("delayMs", "20")),
          Double.parseDouble(kv.getOrDefault("reorder", "0")));
      kv.keySet().removeAll(java.util.List.of("seed", "drop", "duplicate", "delay", "delayMs",
          "reorder"));
      if (!kv.isEmpty()) {
        throw new IllegalArgumentException("fault plan: unknown keys " + kv.keySet());
      }
      return plan;
    } catch (NumberFormatException e) {
      throw new IllegalArgumentException("fault plan: not a number in '" + spec + "'", e);
    }
  }

  @Override
  public String toString() {
    return "seed=" + seed + ",drop=" + drop + ",duplicate=" + duplicate + ",delay=" + delay
        + ",delayMs=" + delayMs + ",reorder=" + reorder;
  }
}
