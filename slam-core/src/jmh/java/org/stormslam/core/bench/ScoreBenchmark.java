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
import org.openjdk.jmh.annotations.Warmup;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.Particle;
import org.stormslam.core.filter.SlamProcessor;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.map.PatchedGrid;
import org.stormslam.core.matching.ScanMatcher;
import org.stormslam.core.sensor.BeamSet;
import org.stormslam.core.sensor.LaserReading;

/**
 * One {@code score()} call — the hot loop of the filter — on a real map: the best particle's
 * map after {@code warmReadings} readings of the dataset, scoring the next reading at the
 * particle's pose. Run with {@code -prof gc} to see that it allocates nothing.
 */
@State(Scope.Benchmark)
@BenchmarkMode(Mode.AverageTime)
@OutputTimeUnit(TimeUnit.MICROSECONDS)
@Warmup(iterations = 3, time = 2)
@Measurement(iterations = 5, time = 2)
@Fork(1)
public class ScoreBenchmark {

  @Param({"aces300", "simbad"})
  String dataset;

  @Param({"150"})
  int warmReadings;

  private PatchedGrid grid;
  private BeamSet beams;
  private ScanMatcher matcher;
  private double x;
  private double y;
  private double theta;

  @Setup
  public void setUp() throws Exception {
    List<LaserReading> readings = BenchData.readings(dataset);
    SlamConfig config =
        BenchData.everyReading(BenchData.config(dataset)).with(Parameter.particles, 5);
    SlamProcessor processor = new SlamProcessor(config);
    for (int i = 0; i < warmReadings; i++) {
      processor.process(readings.get(i));
    }
    Particle best = processor.bestParticle();
    grid = best.grid();
    beams = new BeamSet(readings.get(warmReadings), config);
    matcher = new ScanMatcher(config);
    Pose2D p = best.pose();
    x = p.x();
    y = p.y();
    theta = p.theta();
  }

  @Benchmark
  public double score() {
    return matcher.score(grid, beams, x, y, theta);
  }
}
