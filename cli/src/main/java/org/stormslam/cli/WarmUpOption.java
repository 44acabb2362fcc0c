package org.stormslam.cli;

import picocli.CommandLine.Option;

/**
 * {@code --warm-up}, for benchmarks: the input is mapped once before the run that is measured
 * and written, as a run (a session) of its own whose outputs are dropped. By then the JVMs have
 * compiled the filter: a cluster's workers are fresh JVMs for each topology, and their JIT
 * would otherwise compile on the cores the ScanMatchers need. Declared once for every mode.
 */
public final class WarmUpOption {

  @Option(names = "--warm-up",
      description = "map the input once first, its outputs dropped: the run measured and written"
          + " finds the JVMs' JIT done (benchmarks)")
  boolean warmUp;

  public boolean asked() {
    return warmUp;
  }
}
