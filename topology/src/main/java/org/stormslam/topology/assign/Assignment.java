package org.stormslam.topology.assign;

/**
 * The result of a reassignment: the task of every new particle, the bytes of map patches that
 * must move (the sum of the per-particle costs) and how many particles leave their parent's task.
 */
public record Assignment(int[] taskOfParticle, long bytesMoved, int particlesMoved) {

  public Assignment {
    taskOfParticle = taskOfParticle.clone();
  }

  @Override
  public int[] taskOfParticle() {
    return taskOfParticle.clone();
  }
}
