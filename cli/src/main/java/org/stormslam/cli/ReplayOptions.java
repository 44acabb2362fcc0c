package org.stormslam.cli;

import java.util.ArrayList;
import java.util.List;
import picocli.CommandLine.Option;

/**
 * How a {@code map} command's gateway replays the input into a running topology: the broker and
 * the pace. Declared once for every mode that replays (local; a cluster's {@code map} too).
 */
public final class ReplayOptions {

  @Option(names = "--rate", defaultValue = "lossless",
      description = "lossless | realtime | max (default: ${DEFAULT-VALUE})")
  String rate;

  @Option(names = "--speed", paramLabel = "X", defaultValue = "1",
      description = "realtime: replay X times as fast as recorded (default: ${DEFAULT-VALUE})")
  double speed;

  @Option(names = "--window", paramLabel = "N", defaultValue = "8",
      description = "lossless: scans in flight at most (default: ${DEFAULT-VALUE}); gated scans"
          + " are answered at once, so a few in flight keep the topology busy")
  int window;

  @Option(names = "--broker", paramLabel = "URL",
      description = "a running AMQP broker (default: $STORMSLAM_BROKER_URL, else embedded)")
  String broker;

  @Option(names = "--view", paramLabel = "[HOST:]PORT",
      description = "serve the live page during the run (host default 127.0.0.1; docs/live-view.md)")
  String view;

  @Option(names = "--foxglove", paramLabel = "[HOST:]PORT", arity = "0..1",
      fallbackValue = "8765",
      description = "stream the run over the Foxglove WebSocket protocol (default 127.0.0.1:8765)")
  String foxglove;

  @Option(names = "--whole-maps",
      description = "the gateway acknowledges no maps: every map travels whole (wire version 1's way)")
  boolean wholeMaps;

  private static final List<String> RATES = List.of("lossless", "realtime", "max");

  public String rate() {
    if (!RATES.contains(rate)) {
      throw new UsageException("--rate " + rate + ": expected one of " + String.join(", ", RATES));
    }
    return rate;
  }

  public int window() {
    if (window < 1) {
      throw new UsageException("--window " + window + ": must be at least 1");
    }
    return window;
  }

  /** The gateway's own options for these: the pace, the live outputs and how maps travel. */
  List<String> gatewayFlags() {
    if (!(speed > 0) || Double.isInfinite(speed)) {
      throw new UsageException("--speed " + speed + ": must be a positive number");
    }
    List<String> flags = new ArrayList<>();
    if (speed != 1) {
      flags.addAll(List.of("--speed", Double.toString(speed)));
    }
    if (wholeMaps) {
      flags.add("--whole-maps");
    }
    if (view != null) {
      flags.addAll(List.of("--view", view));
    }
    if (foxglove != null) {
      flags.addAll(List.of("--foxglove", foxglove));
    }
    return flags;
  }

  /** The broker URL given, else {@code STORMSLAM_BROKER_URL}, else null (embedded). */
  public String broker() {
    return broker != null ? broker : System.getenv("STORMSLAM_BROKER_URL");
  }
}
