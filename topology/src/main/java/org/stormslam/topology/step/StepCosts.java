package org.stormslam.topology.step;

import java.util.List;
import org.stormslam.core.filter.FilterStep;
import org.stormslam.core.wire.PoseReply.Timing;
import org.stormslam.topology.messages.TaskStepReport;

/** The tasks' costs of one step, summed and compared: the step's timing trace. */
final class StepCosts {

  private long evaluations;
  private double scanMatchMs;
  private double mapUpdateMs;
  private double computeSum;
  private double computeMax;
  private double gcMax;

  void add(TaskStepReport r) {
    evaluations += r.scoreEvaluations();
    scanMatchMs += r.scanMatchMs();
    mapUpdateMs += r.mapUpdateMs();
    computeSum += r.computeMs();
    computeMax = Math.max(computeMax, r.computeMs());
    gcMax = Math.max(gcMax, r.gcMs());
  }

  List<Timing> timings(int taskCount, double resampleMs, FilterStep.Decision d,
      double assignmentMs, int moved, int liveTasks) {
    double computeMean = computeSum / taskCount;
    return List.of(
        new Timing("score_evaluations", evaluations),
        new Timing("scan_match_ms", scanMatchMs),
        new Timing("map_update_ms", mapUpdateMs),
        new Timing("resample_ms", resampleMs),
        new Timing("resampled", d.resampled() ? 1 : 0),
        new Timing("neff", d.neff()),
        new Timing("compute_mean_ms", computeMean),
        new Timing("compute_max_ms", computeMax),
        new Timing("imbalance_ms", computeMax - computeMean),
        new Timing("assignment_ms", assignmentMs),
        new Timing("particles_moved", moved),
        new Timing("live_tasks", liveTasks),
        new Timing("gc_ms", gcMax));
  }
}
