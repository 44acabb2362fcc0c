package org.stormslam.topology.messages;

import java.util.List;
import org.stormslam.core.filter.ParticleValue;

/** ScanMatcher task → resampler: the values (never the maps) of the task's particles. */
public record ParticleValuesMessage(
    String session, long step, int taskId, List<ParticleValue> values) {

  public ParticleValuesMessage {
    MessageChecks.session(session);
    MessageChecks.step(step);
    MessageChecks.nonNegative(taskId, "task id");
    values = List.copyOf(values);
  }
}
