package org.stormslam.topology.messages;

import java.util.List;

/**
 * Resampler → all tasks (broadcast), once per step. After a resampling, new particle j
 * descends from old particle {@code parentOfParticle[j]}, lives on task
 * {@code taskOfParticle[j]}, and {@code missingPatches.get(j)} lists the ids of its parent's
 * patches that this task does not hold yet (empty when j stays with its parent): those are the
 * ones the parent's task must send. Without a resampling all three are empty
 * ({@link #unchanged}). Arrays are copied in and out.
 */
public record AssignmentMessage(
    String session,
    long step,
    int[] taskOfParticle,
    int[] parentOfParticle,
    List<long[]> missingPatches) {

  public AssignmentMessage {
    MessageChecks.session(session);
    MessageChecks.step(step);
    if (taskOfParticle.length != parentOfParticle.length
        || taskOfParticle.length != missingPatches.size()) {
      throw new IllegalArgumentException(taskOfParticle.length + " tasks, "
          + parentOfParticle.length + " parents, " + missingPatches.size() + " patch lists");
    }
    for (int j = 0; j < taskOfParticle.length; j++) {
      MessageChecks.nonNegative(taskOfParticle[j], "task of particle " + j);
      MessageChecks.nonNegative(parentOfParticle[j], "parent of particle " + j);
    }
    taskOfParticle = taskOfParticle.clone();
    parentOfParticle = parentOfParticle.clone();
    missingPatches = missingPatches.stream().map(long[]::clone).toList();
  }

  /** The broadcast of a step without resampling: every particle stays where it is. */
  public static AssignmentMessage unchanged(String session, long step) {
    return new AssignmentMessage(session, step, new int[0], new int[0], List.of());
  }

  public boolean resampled() {
    return taskOfParticle.length > 0;
  }

  @Override
  public int[] taskOfParticle() {
    return taskOfParticle.clone();
  }

  @Override
  public int[] parentOfParticle() {
    return parentOfParticle.clone();
  }

  @Override
  public List<long[]> missingPatches() {
    return missingPatches.stream().map(long[]::clone).toList();
  }

  /** The ids of new particle j's patches its destination lacks (a copy). */
  public long[] missingPatches(int j) {
    return missingPatches.get(j).clone();
  }
}
