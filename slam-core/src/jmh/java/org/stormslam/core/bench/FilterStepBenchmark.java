package org.stormslam.core.bench;

import java.util.List;
import java.util.concurrent.TimeUnit;
import org.openjdk.jmh.annotations.Benchmark;
import org.openjdk.jmh.annotations.BenchmarkMode;
import org.openjdk.jmh.annotations.Fork;
import org.openjdk.jmh.annotations.Measurement;
import org.openjdk.jmh.annotations.Mode;
import org.openjdk.jmh.annotations.OutputTimeUnit;
import org.openjdk.jmh.annotations.Param;
import org.openjdk.jmh.annotations.Scope;
import org.openjdk.jmh.annotations.Setup;
import org.openjdk.jmh.annotations.State;
import org.openjdk.jmh.annotations.TearDown;
import org.openjdk.jmh.annotations.Warmup;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.SlamProcessor;
import org.stormslam.core.sensor.LaserReading;

/**
 * Time per processed reading of the serial filter on the paper's grid (its Table 2): 20 / 60 /
 * 100 particles × ACES (180 beams) and Simbad (640 beams), every reading processed, the paper's
 * map sizes; {@code cutoff} = the paper's maxScoreEvaluations (0 = off, 140 = the paper's
 * "with cutoff" row). One operation is one reading; at the end of the log the filter starts
 * over on a fresh processor (the first reading of a run only registers the scan).
 *
 * <p>{@code config=ros} with the default gate gives the ROS defaults on ACES (30 particles).
 * {@code threads} spreads the particle updates of a step over that many threads
 * ({@code -p threads=1,2} compares them in one run).
 */
@State(Scope.Benchmark)
@BenchmarkMode(Mode.AverageTime)
@OutputTimeUnit(TimeUnit.MILLISECONDS)
@Warmup(iterations = 1, time = 15)
@Measurement(iterations = 3, time = 10)
@Fork(value = 1, jvmArgs = {"-Xmx1536m"})
public class FilterStepBenchmark {

  @Param({"aces", "simbad"})
  String dataset;

  @Param({"20", "60", "100"})
  int particles;

  @Param({"0"})
  int cutoff;

  /** "paper": the dataset's paper config, every reading processed; "ros": the ROS defaults. */
  @Param({"paper"})
  String config;

  /** 0 or 1 overrides the config's improvedProposal (on in "ros", off in "paper"); −1 keeps it. */
  @Param({"-1"})
  int improvedProposal;

  /** Threads for the particle updates (the output is the same for any number). */
  @Param({"1"})
  int threads;

  private List<LaserReading> readings;
  private SlamConfig slamConfig;
  private SlamProcessor processor;
  private int next;

  @Setup
  public void setUp() throws Exception {
    readings = BenchData.readings(dataset);
    SlamConfig base =
        config.equals("ros")
            ? BenchData.config("ros")
            : BenchData.everyReading(BenchData.config(dataset));
    slamConfig =
        base.with(Parameter.particles, particles).with(Parameter.maxScoreEvaluations, cutoff);
    if (improvedProposal >= 0) {
      slamConfig = slamConfig.with(Parameter.improvedProposal, improvedProposal);
    }
    processor = new SlamProcessor(slamConfig, threads);
  }

  @TearDown
  public void tearDown() {
    processor.close();
  }

  /** Feeds readings until one is processed (every one, except under the ROS gate). */
  @Benchmark
  public Object processedReading() {
    while (true) {
      if (next == readings.size()) {
        next = 0;
        processor.close();
        processor = new SlamProcessor(slamConfig, threads);
      }
      var step = processor.process(readings.get(next++));
      if (step.isPresent()) {
        return step.get();
      }
    }
  }
}
