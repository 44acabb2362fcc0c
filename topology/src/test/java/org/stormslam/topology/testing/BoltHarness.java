package org.stormslam.topology.testing;

import java.util.ArrayList;
import java.util.Arrays;
import java.util.Collection;
import java.util.Collections;
import java.util.HashMap;
import java.util.List;
import java.util.Map;
import java.util.concurrent.CopyOnWriteArrayList;
import java.util.concurrent.atomic.AtomicBoolean;
import org.apache.storm.Constants;
import org.apache.storm.generated.Bolt;
import org.apache.storm.generated.ComponentCommon;
import org.apache.storm.generated.SpoutSpec;
import org.apache.storm.generated.StormTopology;
import org.apache.storm.generated.StreamInfo;
import org.apache.storm.metrics2.StormMetricRegistry;
import org.apache.storm.task.IOutputCollector;
import org.apache.storm.task.OutputCollector;
import org.apache.storm.task.TopologyContext;
import org.apache.storm.topology.IRichBolt;
import org.apache.storm.tuple.Fields;
import org.apache.storm.tuple.Tuple;
import org.apache.storm.tuple.TupleImpl;
import org.stormslam.topology.SlamTopology;
import org.stormslam.topology.settings.TopologySettings;

/**
 * One bolt of the real topology, outside Storm: prepared with a real {@link TopologyContext}
 * of {@link SlamTopology#build} (the declared streams and fields, the task layout, metrics),
 * fed tuples built against that context, its emits recorded per stream.
 */
public final class BoltHarness {

  /** Records what a bolt emits (per stream), acks and fails; safe across threads. */
  public static final class RecordingCollector implements IOutputCollector {
    private final Map<String, List<List<Object>>> emitted = new HashMap<>();
    public final List<Tuple> acked = new CopyOnWriteArrayList<>();
    public final List<Tuple> failed = new CopyOnWriteArrayList<>();
    public final List<Throwable> errors = new CopyOnWriteArrayList<>();

    @Override
    public synchronized List<Integer> emit(String stream, Collection<Tuple> anchors,
        List<Object> tuple) {
      // a copy that keeps nulls, as Storm does (a field may be null)
      emitted.computeIfAbsent(stream, s -> new ArrayList<>())
          .add(Collections.unmodifiableList(new ArrayList<>(tuple)));
      notifyAll();
      return List.of();
    }

    @Override
    public synchronized void emitDirect(int task, String stream, Collection<Tuple> anchors,
        List<Object> tuple) {
      emit(stream, anchors, tuple);
    }

    /** The values emitted on {@code stream} so far, in order. */
    public synchronized List<List<Object>> on(String stream) {
      return new ArrayList<>(emitted.getOrDefault(stream, List.of()));
    }

    /** The first field of every tuple emitted on {@code stream} (our streams' message). */
    public <T> List<T> messages(String stream, Class<T> type) {
      List<T> out = new ArrayList<>();
      for (List<Object> values : on(stream)) {
        out.add(type.cast(values.get(0)));
      }
      return out;
    }

    /** Waits (at most {@code millis}) until {@code stream} has {@code count} tuples. */
    public synchronized boolean await(String stream, int count, long millis)
        throws InterruptedException {
      long deadline = System.currentTimeMillis() + millis;
      while (emitted.getOrDefault(stream, List.of()).size() < count) {
        long left = deadline - System.currentTimeMillis();
        if (left <= 0) {
          return false;
        }
        wait(left);
      }
      return true;
    }

    @Override
    public void ack(Tuple input) {
      acked.add(input);
    }

    @Override
    public void fail(Tuple input) {
      failed.add(input);
    }

    @Override
    public void resetTimeout(Tuple input) {}

    @Override
    public void flush() {}

    @Override
    public void reportError(Throwable error) {
      errors.add(error);
    }
  }

  public final TopologyContext context;
  public final RecordingCollector collector = new RecordingCollector();
  public final Map<String, Object> conf;

  private BoltHarness(TopologyContext context, Map<String, Object> conf) {
    this.context = context;
    this.conf = conf;
  }

  /**
   * Prepares {@code bolt} as task {@code taskIndex} of {@code component} in the topology that
   * {@code settings} builds, with {@code extraConf} added to its configuration.
   */
  public static BoltHarness prepare(IRichBolt bolt, String component, int taskIndex,
      TopologySettings settings, Map<String, Object> extraConf) {
    StormTopology topology = SlamTopology.build(settings);
    Map<String, Object> conf = new HashMap<>(SlamTopology.config(settings));
    conf.putAll(extraConf);
    Map<String, ComponentCommon> components = new HashMap<>();
    for (Map.Entry<String, SpoutSpec> e : topology.get_spouts().entrySet()) {
      components.put(e.getKey(), e.getValue().get_common());
    }
    for (Map.Entry<String, Bolt> e : topology.get_bolts().entrySet()) {
      components.put(e.getKey(), e.getValue().get_common());
    }
    Map<Integer, String> taskToComponent = new HashMap<>();
    Map<String, List<Integer>> componentTasks = new HashMap<>();
    Map<String, Map<String, Fields>> streamFields = new HashMap<>();
    int next = 1;
    for (String id : components.keySet().stream().sorted().toList()) {
      ComponentCommon c = components.get(id);
      List<Integer> tasks = new ArrayList<>();
      for (int k = 0; k < Math.max(1, c.get_parallelism_hint()); k++) {
        taskToComponent.put(next, id);
        tasks.add(next++);
      }
      componentTasks.put(id, tasks);
      Map<String, Fields> streams = new HashMap<>();
      for (Map.Entry<String, StreamInfo> s : c.get_streams().entrySet()) {
        streams.put(s.getKey(), new Fields(s.getValue().get_output_fields()));
      }
      streamFields.put(id, streams);
    }
    taskToComponent.put((int) Constants.SYSTEM_TASK_ID, Constants.SYSTEM_COMPONENT_ID);
    componentTasks.put(Constants.SYSTEM_COMPONENT_ID, List.of((int) Constants.SYSTEM_TASK_ID));
    streamFields.put(Constants.SYSTEM_COMPONENT_ID,
        Map.of(Constants.SYSTEM_TICK_STREAM_ID, new Fields("rate_secs")));
    int taskId = componentTasks.get(component).get(taskIndex);
    TopologyContext context = new TopologyContext(topology, conf, taskToComponent,
        componentTasks, streamFields, new HashMap<>(), "bolt-test", null, null, taskId, 6700,
        new ArrayList<>(taskToComponent.keySet()), new HashMap<>(), new HashMap<>(),
        new HashMap<>(), new HashMap<>(), new AtomicBoolean(false), new StormMetricRegistry());
    BoltHarness h = new BoltHarness(context, conf);
    bolt.prepare(conf, context, new OutputCollector(h.collector));
    return h;
  }

  /** A tuple from task {@code sourceIndex} of {@code source} on {@code stream}. */
  public Tuple tuple(String source, int sourceIndex, String stream, Object... values) {
    int task = context.getComponentTasks(source).get(sourceIndex);
    return new TupleImpl(context, Arrays.asList(values), source, task, stream); // nulls allowed
  }

  /** A tick tuple, as Storm sends every {@code topology.tick.tuple.freq.secs}. */
  public Tuple tick() {
    return new TupleImpl(context, Collections.singletonList(1), Constants.SYSTEM_COMPONENT_ID,
        (int) Constants.SYSTEM_TASK_ID, Constants.SYSTEM_TICK_STREAM_ID);
  }
}
