package org.stormslam.topology.messages;

/** ScanMatcher task → dispatcher: the task has finished step {@code step} (maps included). */
public record ReadyMessage(String session, long step, int taskId) {

  public ReadyMessage {
    MessageChecks.session(session);
    MessageChecks.step(step);
    MessageChecks.nonNegative(taskId, "task id");
  }
}
