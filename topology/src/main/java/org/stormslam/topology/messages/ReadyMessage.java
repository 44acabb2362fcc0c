package org.stormslam.topology.messages;

/**
 * ScanMatcher task → dispatcher: the task has finished step {@code step}, maps included.
 *
 * @param exchangeMs from the task's report to the resampler until ready: waiting for the
 *     assignment and moving maps
 * @param bytesSent bytes of map transfers this task sent in the step
 * @param completed false when the task gave up waiting (timeout) and kept its particles
 */
public record ReadyMessage(
    String session, long step, int taskId, double exchangeMs, long bytesSent, boolean completed) implements SessionMessage {

  public ReadyMessage {
    MessageChecks.session(session);
    MessageChecks.step(step);
    MessageChecks.nonNegative(taskId, "task id");
    MessageChecks.duration(exchangeMs, "exchange time");
    if (bytesSent < 0) {
      throw new IllegalArgumentException("negative bytes sent: " + bytesSent);
    }
  }
}
