package org.stormslam.topology.idle;

import java.util.Arrays;
import java.util.HashSet;
import java.util.Map;
import java.util.Set;
import java.util.concurrent.TimeUnit;
import org.apache.storm.generated.GlobalStreamId;
import org.apache.storm.hooks.BaseTaskHook;
import org.apache.storm.hooks.info.BoltExecuteInfo;
import org.apache.storm.hooks.info.EmitInfo;
import org.apache.storm.task.TopologyContext;
import org.apache.storm.utils.Utils;

/**
 * Rings the bells of the tasks a bolt or spout emits to, and hangs a bolt task's own bell on its
 * executor thread. Installed on every task by {@code topology.auto.task.hooks}.
 *
 * <p>Storm calls the emit hook before it queues the tuple: the woken task may look too early.
 * So the targets are rung again once the bolt's {@code execute} has returned (by then every
 * tuple it emitted is queued), and a rung thread polls briefly before it parks again
 * ({@link DoorbellWait}).
 *
 * <p>Only a bolt task whose every source task runs in the same worker is rung for each tuple,
 * so only it hangs a bell: it waits up to {@link #LONGEST_RUNG} between looks at its queue
 * (its tick tuples come that late at most). A ring cannot cross workers: a task fed from
 * another worker keeps Storm's progressive wait. A spout's input is the broker, not tuples: the
 * spout hangs its own bell and its broker consumer rings it ({@code LaserScanSpout}).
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
    if (!isBolt) {
      return;
    }
    Set<Integer> here = new HashSet<>(context.getThisWorkerTasks());
    boolean sourcesHere = true;
    for (GlobalStreamId source : context.getThisSources().keySet()) {
      sourcesHere &= Utils.isSystemId(source.get_componentId())
          || here.containsAll(context.getComponentTasks(source.get_componentId()));
    }
    toHang = sourcesHere;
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
