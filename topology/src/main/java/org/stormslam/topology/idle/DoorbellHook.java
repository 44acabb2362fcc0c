package org.stormslam.topology.idle;

import java.util.Arrays;
import java.util.Map;
import java.util.concurrent.TimeUnit;
import org.apache.storm.hooks.BaseTaskHook;
import org.apache.storm.hooks.info.BoltExecuteInfo;
import org.apache.storm.hooks.info.EmitInfo;
import org.apache.storm.task.TopologyContext;

/**
 * Rings the bells of the tasks a bolt or spout emits to, and hangs a bolt task's own bell on its
 * executor thread. Installed on every task by {@code topology.auto.task.hooks}.
 *
 * <p>Storm calls the emit hook before it queues the tuple: the woken task may look too early.
 * So the targets are rung again once the bolt's {@code execute} has returned (by then every
 * tuple it emitted is queued), and a rung thread polls briefly before it parks again
 * ({@link DoorbellWait}).
 *
 * <p>Every bolt task hangs a bell after its first tuple and waits up to {@link #LONGEST_RUNG}
 * between looks at its queue (its tick tuples come that late at most). A ring from this hook
 * cannot cross workers: a tuple from another worker rings the bells of the receiving worker's
 * tasks as Storm reads it ({@link RingingTupleSerializer}). A spout's input is the broker, not
 * tuples: the spout hangs its own bell and its broker consumer rings it ({@code LaserScanSpout}).
 */
public final class DoorbellHook extends BaseTaskHook {

  /** The longest idle wait of a task rung for every tuple: bounds its tick tuples' delay. */
  public static final long LONGEST_RUNG = TimeUnit.MILLISECONDS.toNanos(20);

  private String topology;
  private Map<Integer, Doorbell> bells;
  private int task;
  /** Whether this task is a bolt whose bell is to be hung, and not yet. */
  private boolean toHang;
  private boolean isBolt;
  /** The tasks emitted to during the current execute, to be rung again after it. */
  private int[] emittedTo = new int[8];
  private int emitted;

  @Override
  public void prepare(Map<String, Object> conf, TopologyContext context) {
    topology = context.getStormId();
    bells = Doorbell.of(topology);
    task = context.getThisTaskId();
    String component = context.getThisComponentId();
    // not Storm's own tasks (__system, ackers): they are not in the topology as submitted
    isBolt = context.getRawTopology().get_bolts().containsKey(component);
    toHang = isBolt;
  }

  @Override
  public void emit(EmitInfo info) {
    for (Integer target : info.outTasks) {
      if (target == null) {
        continue;
      }
      Doorbell.ring(bells, target);
      if (isBolt) {
        remember(target);
      }
    }
  }

  /** After each execute, on the executor's thread. */
  @Override
  public void boltExecute(BoltExecuteInfo info) {
    if (toHang) {
      Doorbell.hang(bells, task, LONGEST_RUNG);
      toHang = false;
    }
    for (int k = 0; k < emitted; k++) {
      Doorbell.ring(bells, emittedTo[k]);
    }
    emitted = 0;
  }

  private void remember(int target) {
    for (int k = 0; k < emitted; k++) {
      if (emittedTo[k] == target) {
        return;
      }
    }
    if (emitted == emittedTo.length) {
      emittedTo = Arrays.copyOf(emittedTo, 2 * emitted);
    }
    emittedTo[emitted++] = target;
  }

  @Override
  public void cleanup() {
    Doorbell.takeDown(topology, bells, task);
  }
}
