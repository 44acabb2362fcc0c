package org.stormslam.topology.bench;

import java.util.SplittableRandom;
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
import org.stormslam.topology.assign.Assignment;
import org.stormslam.topology.assign.HungarianAssignment;
import org.stormslam.topology.assign.RandomProblems;
import org.stormslam.topology.assign.ReassignmentProblem;

/**
 * One reassignment after resampling, cost table included: N particles over p tasks, maps of up
 * to 300 patches drawn from a shared pool (see {@link RandomProblems}). It runs once per resampling step and must stay well
 * below a filter step (50–500 ms).
 */
@State(Scope.Benchmark)
@BenchmarkMode(Mode.AverageTime)
@OutputTimeUnit(TimeUnit.MILLISECONDS)
@Warmup(iterations = 3, time = 2)
@Measurement(iterations = 5, time = 2)
@Fork(1)
public class AssignmentBenchmark {

  @Param({"100", "1000"})
  int particles;

  @Param({"4"})
  int tasks;

  /** "skewed": many parents, children skewed to a few; "oneParent": every child of one. */
  @Param({"skewed", "oneParent"})
  String resampling;

  private ReassignmentProblem problem;

  @Setup
  public void setUp() {
    problem = RandomProblems.generate(
        new SplittableRandom(42), particles, tasks, 300, resampling.equals("oneParent"));
  }

  @Benchmark
  public Assignment assign() {
    return HungarianAssignment.assign(problem);
  }
}
