package org.stormslam.topology.checkpoint;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import java.nio.ByteBuffer;
import java.time.Duration;
import java.util.ArrayList;
import java.util.HashSet;
import java.util.List;
import java.util.Map;
import java.util.Set;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.topology.kryo.SlamKryo;
import org.stormslam.topology.messages.MapTransferMessage;
import org.stormslam.topology.messages.TaskCheckpoint;
import org.stormslam.topology.settings.TopologySettings;

/**
 * The checkpoints of a topology, from its Storm configuration: {@code stormslam.checkpoint.store}
 * = {@code memory} (the JVM's store: local mode), {@code redis} (a Redis server, {@code
 * stormslam.checkpoint.redis.url}: a cluster, whose workers may die) or {@code none} (no
 * checkpoints: a lost task's particles are dropped, as without recovery), and {@code
 * stormslam.checkpoint.interval} = K, a checkpoint after every K-th step. Also the store's key
 * names, so every participant agrees, and what a participant does when the store fails: it logs
 * once, counts, and goes on without that checkpoint ({@link #attempt}).
 */
public final class Checkpoints {

  private static final Logger LOG = LoggerFactory.getLogger(Checkpoints.class);

  public static final String KEY_STORE = "stormslam.checkpoint.store";
  public static final String KEY_INTERVAL = "stormslam.checkpoint.interval";
  /**
   * {@code redis://[[USER]:PASSWORD@]HOST[:PORT][/DB]}, or {@code env:NAME}: read from that
   * variable in each worker (a password then stays out of the topology's configuration).
   */
  public static final String KEY_REDIS_URL = "stormslam.checkpoint.redis.url";
  public static final String DEFAULT_REDIS_URL = "redis://127.0.0.1:6379/0";
  /** The Redis URL in each worker's environment (a cluster's supervisors are started with it). */
  public static final String REDIS_FROM_WORKER_ENVIRONMENT = "env:STORMSLAM_REDIS_URL";
  public static final int DEFAULT_INTERVAL = 25;
  /** The step "before step 0": rewinding to it starts the session over. */
  public static final long START = -1;

  private static final String COMPLETE = "complete";
  private static final String SCAN = "scan.";
  private static final int SCAN_BATCH = 256;

  /** A Kryo per thread: the participants of a JVM share its checkpoints. */
  private static final ThreadLocal<Kryo> KRYO = ThreadLocal.withInitial(SlamKryo::create);

  private final CheckpointStore store;
  private final int interval;
  /** Whether the last store call of this participant failed: an outage is logged once. */
  private volatile boolean failing;

  private Checkpoints(CheckpointStore store, int interval) {
    this.store = store;
    this.interval = interval;
  }

  /** The topology's checkpoints, or null when they are off. */
  public static Checkpoints fromStormConf(Map<String, Object> conf) {
    Object kind = conf.getOrDefault(KEY_STORE, "none");
    int interval = ((Number) conf.getOrDefault(KEY_INTERVAL, DEFAULT_INTERVAL)).intValue();
    if (interval < 1) {
      throw new IllegalArgumentException(KEY_INTERVAL + " must be ≥ 1: " + interval);
    }
    return switch (String.valueOf(kind)) {
      case "none" -> null;
      case "memory" -> new Checkpoints(InMemoryCheckpointStore.JVM, interval);
      case "redis" -> new Checkpoints(RedisCheckpointStore.of(
          TopologySettings.resolve(String.valueOf(conf.getOrDefault(KEY_REDIS_URL,
              DEFAULT_REDIS_URL)), "Redis URL"),
          // a store call never outlasts a step phase
          Duration.ofMillis(((Number) conf.getOrDefault(TopologySettings.KEY_STEP_TIMEOUT_MS,
              TopologySettings.DEFAULT_STEP_TIMEOUT.toMillis())).longValue())), interval);
      default -> throw new IllegalArgumentException(KEY_STORE + ": unknown store '" + kind
          + "' (memory, redis or none)");
    };
  }

  /** A topology's checkpoints in {@code store} (tests: a store of their own). */
  public static Checkpoints of(CheckpointStore store, int interval) {
    return new Checkpoints(store, interval);
  }

  public CheckpointStore store() {
    return store;
  }

  /** Whether the state after step {@code step} is checkpointed. */
  public boolean isCheckpoint(long step) {
    return (step + 1) % interval == 0;
  }

  public static String patchKey(long patchId) {
    return "patch." + patchId;
  }

  public static String taskKey(long step, int taskId) {
    return "task." + step + "." + taskId;
  }

  public static String resamplerKey(long step) {
    return "resampler." + step;
  }

  public static String dispatcherKey(long step) {
    return "dispatcher." + step;
  }

  public static String scanKey(int readingIndex) {
    return SCAN + readingIndex;
  }

  /**
   * A scan the dispatcher took, as the session's log keeps it: what a restarted dispatcher takes
   * again after its last checkpoint, and what a restarted map builder builds from.
   *
   * @param processed whether the update gate let it through (a step was made of it)
   */
  public record TakenScan(int index, long sequence, boolean processed, LaserReading reading) {}

  /** Adds {@code s} to the session's log (kept until the session ends). */
  public void log(String session, TakenScan s) {
    Output out = new Output(1024, SlamKryo.MAX_MESSAGE_BYTES);
    out.writeVarLong(s.sequence(), true);
    out.writeBoolean(s.processed());
    KRYO.get().writeObject(out, s.reading());
    store.put(session, scanKey(s.index()), out.toBytes());
  }

  /** The logged scans from reading {@code from} on, in order (fetched a batch at a time). */
  public List<TakenScan> scansFrom(String session, int from) {
    List<TakenScan> out = new ArrayList<>();
    for (int first = from; ; first += SCAN_BATCH) {
      List<String> keys = new ArrayList<>(SCAN_BATCH);
      for (int i = first; i < first + SCAN_BATCH; i++) {
        keys.add(scanKey(i));
      }
      List<byte[]> batch = store.getAll(session, keys);
      for (int k = 0; k < SCAN_BATCH; k++) {
        byte[] bytes = batch.get(k);
        if (bytes == null) {
          return out;
        }
        Input in = new Input(bytes);
        long sequence = in.readVarLong(true);
        boolean processed = in.readBoolean();
        out.add(new TakenScan(first + k, sequence, processed,
            KRYO.get().readObject(in, LaserReading.class)));
      }
    }
  }

  /**
   * Whether the session has begun and not ended: a participant that does not know it has lost
   * its state (its worker was restarted) and restores it from the store.
   */
  public boolean hasSession(String session) {
    boolean[] has = new boolean[1];
    attempt("a participant", session, () -> has[0] = store.has(session, scanKey(0)));
    return has[0];
  }

  /**
   * Runs one store operation of participant {@code who} for {@code session}: true when it
   * succeeded; false when the store failed, which is logged (the first failure of a run of
   * them, and the recovery after) and leaves the checkpoint incomplete. The caller counts
   * {@code checkpoint_errors}.
   */
  public boolean attempt(String who, String session, Runnable operation) {
    try {
      operation.run();
      if (failing) {
        failing = false;
        LOG.info("session {}: {}: the checkpoint store answers again", session, who);
      }
      return true;
    } catch (CheckpointException e) {
      if (!failing) {
        failing = true;
        LOG.error("session {}: {}: no checkpoint while the store fails: {}", session, who,
            e.getMessage());
      }
      return false;
    }
  }

  /**
   * Marks checkpoint {@code step} complete when every part of it is written: the part of each
   * of {@code liveTasks}, the resampler's and the dispatcher's. What only older checkpoints
   * needed goes: their parts, and the patches no particle of this one holds (a patch id never
   * comes back once no particle holds it); the log of scans stays.
   *
   * @return the bytes the store holds for the session now
   * @throws CheckpointException when a part is missing (its writer failed; the last complete
   *     checkpoint stays what it was) or the store fails
   */
  public long complete(String session, long step, int[] liveTasks) {
    Set<String> keys = store.keys(session);
    Set<String> parts = new HashSet<>();
    parts.add(resamplerKey(step));
    parts.add(dispatcherKey(step));
    for (int t : liveTasks) {
      parts.add(taskKey(step, t));
    }
    for (String part : parts) {
      if (!keys.contains(part)) {
        throw new CheckpointException("checkpoint " + step + " is incomplete: " + part
            + " was not written");
      }
    }
    store.put(session, COMPLETE, ByteBuffer.allocate(8).putLong(step).array());
    Set<String> keep = new HashSet<>(parts);
    keep.add(COMPLETE);
    for (String key : keys) {
      if (key.startsWith(SCAN)) {
        keep.add(key);
      } else if (key.startsWith("task." + step + ".")) {
        keep.add(key);
        TaskCheckpoint part = SlamKryo.decode(KRYO.get(), store.get(session, key),
            TaskCheckpoint.class);
        for (MapTransferMessage m : part.maps()) {
          for (long id : m.allPatchIds()) {
            keep.add(patchKey(id));
          }
        }
      }
    }
    List<String> drop = new ArrayList<>();
    for (String key : keys) {
      if (!keep.contains(key)) {
        drop.add(key);
      }
    }
    store.deleteAll(session, drop);
    return store.bytes(session);
  }

  /**
   * What the store holds of a session, for an operator ({@code cluster status}).
   *
   * @param lastComplete the last complete checkpoint, or {@link #START}
   * @param liveTasks the tasks whose parts it has (the live tasks at that checkpoint)
   * @param scansLogged the dispatcher's log of the scans it took
   */
  public record Status(String session, long lastComplete, List<Integer> liveTasks,
      int scansLogged, long bytes) {}

  public Status status(String session) {
    long last = lastComplete(session);
    List<Integer> live = new ArrayList<>();
    int scans = 0;
    String parts = "task." + last + ".";
    for (String key : store.keys(session)) {
      if (key.startsWith(SCAN)) {
        scans++;
      } else if (key.startsWith(parts)) {
        live.add(Integer.parseInt(key.substring(parts.length())));
      }
    }
    live.sort(null);
    return new Status(session, last, live, scans, store.bytes(session));
  }

  /** The last complete checkpoint, or {@link #START} when there is none yet. */
  public long lastComplete(String session) {
    byte[] v = store.get(session, COMPLETE);
    return v == null ? START : ByteBuffer.wrap(v).getLong();
  }
}
