package org.stormslam.cli;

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

  @Option(names = "--window", paramLabel = "N", defaultValue = "8",
      description = "lossless: scans in flight at most (default: ${DEFAULT-VALUE}); gated scans"
          + " are answered at once, so a few in flight keep the topology busy")
  int window;

  @Option(names = "--broker", paramLabel = "URL",
      description = "a running AMQP broker (default: $STORMSLAM_BROKER_URL, else embedded)")
  String broker;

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

  /** The broker URL given, else {@code STORMSLAM_BROKER_URL}, else null (embedded). */
  public String broker() {
    return broker != null ? broker : System.getenv("STORMSLAM_BROKER_URL");
  }
}
