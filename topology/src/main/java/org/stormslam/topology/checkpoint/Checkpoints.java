package org.stormslam.topology.checkpoint;

import com.esotericsoftware.kryo.Kryo;
import java.nio.ByteBuffer;
import java.util.HashSet;
import java.util.Map;
import java.util.Set;
import org.stormslam.topology.kryo.SlamKryo;
import org.stormslam.topology.messages.MapTransferMessage;
import org.stormslam.topology.messages.TaskCheckpoint;

/**
 * The checkpoints of a topology, from its Storm configuration: {@code stormslam.checkpoint.store}
 * = {@code memory} (the JVM's store: local mode) or {@code none} (no checkpoints: a lost task's
 * particles are dropped, as without recovery), and {@code stormslam.checkpoint.interval} = K,
 * a checkpoint after every K-th step. Also the store's key names, so every participant agrees.
 */
public final class Checkpoints {

  public static final String KEY_STORE = "stormslam.checkpoint.store";
  public static final String KEY_INTERVAL = "stormslam.checkpoint.interval";
  public static final int DEFAULT_INTERVAL = 25;
  /** The step "before step 0": rewinding to it starts the session over. */
  public static final long START = -1;

  private static final String COMPLETE = "complete";

  private final CheckpointStore store;
  private final int interval;
  /** For reading task parts when a checkpoint completes (one thread: the dispatcher's). */
  private Kryo kryo;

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
      default -> throw new IllegalArgumentException(KEY_STORE + ": unknown store '" + kind
          + "' (memory or none)");
    };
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

  /**
   * Checkpoint {@code step} is complete: every part of it is written. What only older
   * checkpoints needed goes: their parts, and the patches no particle of this one holds (a
   * patch id never comes back once no particle holds it).
   *
   * @return the bytes the store holds for the session now
   */
  public long complete(String session, long step) {
    store.put(session, COMPLETE, ByteBuffer.allocate(8).putLong(step).array());
    if (kryo == null) {
      kryo = SlamKryo.create();
    }
    Set<String> keep = new HashSet<>();
    keep.add(COMPLETE);
    keep.add(resamplerKey(step));
    for (String key : store.keys(session)) {
      if (key.startsWith("task." + step + ".")) {
        keep.add(key);
        TaskCheckpoint part = SlamKryo.decode(kryo, store.get(session, key), TaskCheckpoint.class);
        for (MapTransferMessage m : part.maps()) {
          for (long id : m.allPatchIds()) {
            keep.add(patchKey(id));
          }
        }
      }
    }
    for (String key : store.keys(session)) {
      if (!keep.contains(key)) {
        store.delete(session, key);
      }
    }
    return store.bytes(session);
  }

  /** The last complete checkpoint, or {@link #START} when there is none yet. */
  public long lastComplete(String session) {
    byte[] v = store.get(session, COMPLETE);
    return v == null ? START : ByteBuffer.wrap(v).getLong();
  }
}
