package org.stormslam.topology.idle;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.io.Input;
import java.util.Map;
import org.apache.storm.Config;
import org.apache.storm.serialization.types.ListDelegateSerializer;
import org.apache.storm.utils.ListDelegate;

/**
 * Storm's serializer of a tuple's values ({@code topology.tuple.serializer}) that also rings
 * the bells of this worker's tasks of the topology each time it reads one: a tuple from another
 * worker is read on the worker's receive thread, just before Storm queues it for its task, so a
 * task fed from another worker can wait on its bell too ({@link DoorbellHook}). Which of the
 * worker's tasks the tuple is for is not known here — each is rung, looks at its queue and parks
 * again (a ring carries no data). Tuples between tasks of one worker are not serialized and
 * ring through the hook.
 */
public final class RingingTupleSerializer extends ListDelegateSerializer {

  private final Map<Integer, Doorbell> bells;

  /** The constructor Storm's serialization factory calls: the topology is in {@code conf}. */
  public RingingTupleSerializer(Kryo kryo, Map<String, Object> conf) {
    this.bells = Doorbell.of(String.valueOf(conf.get(Config.STORM_ID)));
  }

  @Override
  public ListDelegate read(Kryo kryo, Input input, Class<? extends ListDelegate> type) {
    ListDelegate values = super.read(kryo, input, type);
    Doorbell.ringAll(bells);
    return values;
  }
}
