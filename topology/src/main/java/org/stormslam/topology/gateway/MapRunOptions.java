package org.stormslam.topology.gateway;

import java.nio.file.Path;
import java.time.Duration;
import picocli.CommandLine.Option;

/**
 * The options {@code stormslam map} has wherever the topology runs (local mode or a cluster):
 * the ScanMatcher tasks, how the gateway replays, the step timeout and where the outputs go.
 */
public final class MapRunOptions {

  @Option(names = "--parallelism", paramLabel = "P", defaultValue = "2",
      description = "ScanMatcher tasks (default: ${DEFAULT-VALUE})")
  public int parallelism;

  @Option(names = "--rate", defaultValue = "lossless",
      description = "lossless | realtime | max (default: ${DEFAULT-VALUE})")
  public String rate;

  @Option(names = "--window", paramLabel = "N", defaultValue = "8",
      description = "lossless: scans in flight at most (default: ${DEFAULT-VALUE}); gated scans"
          + " are answered at once, so a few in flight keep the topology busy")
  public int window;

  @Option(names = "--out", paramLabel = "DIR", defaultValue = "out",
      description = "output folder (default: ${DEFAULT-VALUE})")
  public Path out;

  @Option(names = "--step-timeout", paramLabel = "SECONDS", defaultValue = "10",
      description = "longest wait of any step phase (default: ${DEFAULT-VALUE})")
  public int stepTimeoutSeconds;

  @Option(names = "--no-progress", description = "no progress bar")
  public boolean noProgress;

  public Duration stepTimeout() {
    return Duration.ofSeconds(stepTimeoutSeconds);
  }

  /** How long the gateway waits for a reply: a step may take up to three timeouts. */
  int replyTimeoutSeconds() {
    return Math.max(30, 4 * stepTimeoutSeconds);
  }
}
