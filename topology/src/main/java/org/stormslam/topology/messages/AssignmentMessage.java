package org.stormslam.topology.messages;

/**
 * Resampler → all tasks (broadcast): after resampling, new particle j descends from old particle
 * {@code parentOfParticle[j]} and lives on task {@code taskOfParticle[j]}. Arrays are copied in
 * and out.
 */
public record AssignmentMessage(
    String session, long step, int[] taskOfParticle, int[] parentOfParticle) {

  public AssignmentMessage {
    MessageChecks.session(session);
    MessageChecks.step(step);
    if (taskOfParticle.length != parentOfParticle.length) {
      throw new IllegalArgumentException(taskOfParticle.length + " tasks but "
          + parentOfParticle.length + " parents");
    }
    for (int j = 0; j < taskOfParticle.length; j++) {
      MessageChecks.nonNegative(taskOfParticle[j], "task of particle " + j);
      MessageChecks.nonNegative(parentOfParticle[j], "parent of particle " + j);
    }
    taskOfParticle = taskOfParticle.clone();
    parentOfParticle = parentOfParticle.clone();
  }

  @Override
  public int[] taskOfParticle() {
    return taskOfParticle.clone();
  }

  @Override
  public int[] parentOfParticle() {
    return parentOfParticle.clone();
  }
}
