package org.stormslam.topology.checkpoint;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import java.nio.ByteBuffer;
import java.util.ArrayList;
import java.util.HashSet;
import java.util.List;
import java.util.Map;
import java.util.Set;
import org.stormslam.core.sensor.LaserReading;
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
  private static final String SCAN = "scan.";

  /** A Kryo per thread: the participants of a JVM share its checkpoints. */
  private static final ThreadLocal<Kryo> KRYO = ThreadLocal.withInitial(SlamKryo::create);

  private final CheckpointStore store;
  private final int interval;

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

  /** The logged scans from reading {@code from} on, in order. */
  public List<TakenScan> scansFrom(String session, int from) {
    List<TakenScan> out = new ArrayList<>();
    for (int i = from; ; i++) {
      byte[] bytes = store.get(session, scanKey(i));
      if (bytes == null) {
        return out;
      }
      Input in = new Input(bytes);
      long sequence = in.readVarLong(true);
      boolean processed = in.readBoolean();
      out.add(new TakenScan(i, sequence, processed,
          KRYO.get().readObject(in, LaserReading.class)));
    }
  }

  /**
   * Whether the session has begun here and not ended: a participant that does not know it lost
   * its state (its worker was restarted) and restores from the store.
   */
  public boolean hasSession(String session) {
    return store.has(session, scanKey(0));
  }

  /**
   * Checkpoint {@code step} is complete: every part of it is written. What only older
   * checkpoints needed goes: their parts, and the patches no particle of this one holds (a
   * patch id never comes back once no particle holds it); the log of scans stays.
   *
   * @return the bytes the store holds for the session now
   */
  public long complete(String session, long step) {
    store.put(session, COMPLETE, ByteBuffer.allocate(8).putLong(step).array());
    Set<String> keep = new HashSet<>();
    keep.add(COMPLETE);
    keep.add(resamplerKey(step));
    keep.add(dispatcherKey(step));
    Set<String> keys = store.keys(session);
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
    for (String key : keys) {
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
