package org.stormslam.topology.messages;

import java.util.concurrent.ThreadLocalRandom;

/**
 * Every participant goes back to the state after checkpoint step {@code toStep} ({@code -1}:
 * the session's start) and the readings after it are processed again, by the tasks in
 * {@code liveTasks} only; step {@code abortedStep} (the one in flight, or the next) will not
 * complete as it was. From the resampler (a task is lost: on the assignment broadcast and to the
 * dispatcher) or from the dispatcher (a step incomplete or past its deadline, a participant
 * restarted: to every ScanMatcher task before the readings done again). Randomness is keyed by
 * (seed, step, particle), so the steps done again equal the ones a fault-free run does.
 *
 * @param id names this rewind, so that each participant applies it once however many copies
 *     reach it; two rewinds of the same steps (a second fault) are told apart by it
 */
public record RewindMessage(long id, String session, long abortedStep, long toStep,
    int[] liveTasks) implements SessionMessage {

  /** A rewind with a new id (random: it only has to differ from every other rewind's). */
  public RewindMessage(String session, long abortedStep, long toStep, int[] liveTasks) {
    this(ThreadLocalRandom.current().nextLong(), session, abortedStep, toStep, liveTasks);
  }

  /** Every task of {@code taskCount}, ascending: the live set of a rewind that takes all in. */
  public static int[] allTasks(int taskCount) {
    int[] all = new int[taskCount];
    for (int t = 0; t < taskCount; t++) {
      all[t] = t;
    }
    return all;
  }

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
