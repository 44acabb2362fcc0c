package org.stormslam.topology.idle;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTimeoutPreemptively;
import static org.junit.jupiter.api.Assertions.assertTrue;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import java.time.Duration;
import java.util.List;
import java.util.Map;
import java.util.concurrent.CountDownLatch;
import java.util.concurrent.FutureTask;
import java.util.concurrent.TimeUnit;
import org.apache.storm.Config;
import org.apache.storm.serialization.SerializationFactory;
import org.apache.storm.utils.ListDelegate;
import org.apache.storm.utils.Utils;
import org.junit.jupiter.api.AfterEach;
import org.junit.jupiter.api.Test;

/**
 * A tuple from another worker wakes the tasks of the receiving worker: Storm's reading of its
 * values rings every bell the topology has hung in this JVM. Hour-long bells make a lost ring a
 * hang, which the timeout turns into a failure.
 */
class RingingTupleSerializerTest {

  private static final String TOPOLOGY = "ringing-serializer-test";
  private static final String OTHER = "another-topology";
  private static final long HOUR = TimeUnit.HOURS.toNanos(1);

  @AfterEach
  void takeDown() {
    for (String topology : List.of(TOPOLOGY, OTHER)) {
      for (int task : Doorbell.hung(topology).keySet()) {
        Doorbell.takeDown(topology, Doorbell.of(topology), task);
      }
    }
  }

  /** Storm's Kryo for the topology, as a worker makes it from the topology's configuration. */
  private static Kryo workerKryo() {
    Map<String, Object> conf = Utils.readDefaultConfig();
    conf.put(Config.STORM_ID, TOPOLOGY);
    conf.put(Config.TOPOLOGY_TUPLE_SERIALIZER, RingingTupleSerializer.class.getName());
    conf.put(Config.TOPOLOGY_FALL_BACK_ON_JAVA_SERIALIZATION, false);
    return SerializationFactory.getKryo(conf);
  }

  /** A thread that hangs a bell for {@code task} and parks on it; its result: whether rung. */
  private static FutureTask<Boolean> parkedOnItsBell(String topology, int task,
      CountDownLatch hung) {
    FutureTask<Boolean> f = new FutureTask<>(() -> {
      Doorbell bell = Doorbell.hang(topology, task, HOUR);
      hung.countDown();
      return bell.await();
    });
    new Thread(f, "executor-" + topology + "-" + task).start();
    return f;
  }

  @Test
  void readingATuplesValuesRingsEveryBellOfItsTopologyInTheWorker() throws Exception {
    Kryo kryo = workerKryo();
    ListDelegate values = new ListDelegate();
    values.setDelegate(List.of("session", 42L));
    Output out = new Output(256, -1);
    kryo.writeObject(out, values);

    CountDownLatch hung = new CountDownLatch(3);
    FutureTask<Boolean> dispatcher = parkedOnItsBell(TOPOLOGY, 3, hung);
    FutureTask<Boolean> resampler = parkedOnItsBell(TOPOLOGY, 4, hung);
    FutureTask<Boolean> elsewhere = parkedOnItsBell(OTHER, 3, hung);
    assertTrue(hung.await(30, TimeUnit.SECONDS));

    ListDelegate read = kryo.readObject(new Input(out.toBytes()), ListDelegate.class);

    assertEquals(List.of("session", 42L), read.getDelegate());
    assertTimeoutPreemptively(Duration.ofSeconds(30), () -> {
      assertTrue(dispatcher.get());
      assertTrue(resampler.get());
    });
    assertEquals(false, elsewhere.isDone(), "another topology's task was woken");
    Doorbell.ringAll(Doorbell.of(OTHER));
    assertTimeoutPreemptively(Duration.ofSeconds(30), () -> assertTrue(elsewhere.get()));
  }
}
