package org.stormslam.topology.messages;

import java.util.List;
import org.stormslam.core.filter.ParticleValue;

/**
 * ScanMatcher task → resampler after a step: the values (never the maps) of the task's
 * particles, the ids of each one's map patches (the resampler's reassignment cost needs them),
 * and what the step cost on the task.
 *
 * @param patchIds {@code patchIds.get(k)} = ids of the patches of {@code values.get(k)}'s map
 * @param computeMs wall time of the task's filter work (motion, matching, weights, map update)
 * @param gcMs garbage-collection time of the task's JVM during that work
 */
public record TaskStepReport(
    String session,
    long step,
    int taskId,
    List<ParticleValue> values,
    List<long[]> patchIds,
    long scoreEvaluations,
    double scanMatchMs,
    double mapUpdateMs,
    double computeMs,
    double gcMs) implements SessionMessage {

  public TaskStepReport {
    MessageChecks.session(session);
    MessageChecks.step(step);
    MessageChecks.nonNegative(taskId, "task id");
    values = List.copyOf(values);
    if (patchIds.size() != values.size()) {
      throw new IllegalArgumentException(
          values.size() + " particle values but " + patchIds.size() + " patch id lists");
    }
    patchIds = patchIds.stream().map(long[]::clone).toList();
    if (scoreEvaluations < 0) {
      throw new IllegalArgumentException("negative score evaluations: " + scoreEvaluations);
    }
    MessageChecks.duration(scanMatchMs, "scan-matching time");
    MessageChecks.duration(mapUpdateMs, "map-update time");
    MessageChecks.duration(computeMs, "compute time");
    MessageChecks.duration(gcMs, "GC time");
  }

  @Override
  public List<long[]> patchIds() {
    return patchIds.stream().map(long[]::clone).toList();
  }
}
