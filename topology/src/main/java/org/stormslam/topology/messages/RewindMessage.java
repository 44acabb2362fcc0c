package org.stormslam.topology.messages;

/**
 * Resampler → every ScanMatcher task (on the assignment broadcast) and the dispatcher: step
 * {@code abortedStep} will not complete (a task is lost); every participant goes back to the
 * state after checkpoint step {@code toStep} ({@code -1}: the session's start) and the readings
 * after it are processed again, by the tasks in {@code liveTasks} only. Randomness is keyed by
 * (seed, step, particle), so the steps done again equal the ones a fault-free run does.
 */
public record RewindMessage(String session, long abortedStep, long toStep, int[] liveTasks) {

  public RewindMessage {
    MessageChecks.session(session);
    MessageChecks.step(abortedStep);
    if (toStep < -1 || toStep >= abortedStep) {
      throw new IllegalArgumentException("rewind of step " + abortedStep + " to " + toStep);
    }
    if (liveTasks.length == 0) {
      throw new IllegalArgumentException("a rewind needs a live task");
    }
    for (int k = 0; k < liveTasks.length; k++) {
      MessageChecks.nonNegative(liveTasks[k], "task id");
      if (k > 0 && liveTasks[k] <= liveTasks[k - 1]) {
        throw new IllegalArgumentException("live tasks must ascend");
      }
    }
    liveTasks = liveTasks.clone();
  }

  @Override
  public int[] liveTasks() {
    return liveTasks.clone();
  }
}
