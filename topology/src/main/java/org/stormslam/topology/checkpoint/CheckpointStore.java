package org.stormslam.topology.checkpoint;

import java.util.ArrayList;
import java.util.Collection;
import java.util.List;
import java.util.Map;
import java.util.Set;

/**
 * Where the filter's state of a session is kept at step boundaries, outside the bolts that hold
 * it: a key → bytes table per session. Keys (see {@link Checkpoints}): every map patch once by
 * its id (frozen patches are immutable, so a checkpoint writes only the patches that are new),
 * each task's partition and the resampler's state per checkpoint step, and the last complete
 * checkpoint. Implementations must be safe to call from every bolt's thread at once.
 */
public interface CheckpointStore {

  void put(String session, String key, byte[] value);

  /** Every entry of {@code values}, as {@link #put} each (a store may send them at once). */
  default void putAll(String session, Map<String, byte[]> values) {
    values.forEach((k, v) -> put(session, k, v));
  }

  /** The value, or null when there is none. */
  byte[] get(String session, String key);

  /**
   * The values of {@code keys}, in their order (null where there is none), as {@link #get}
   * each (a store may fetch them at once: a restore reads thousands of patches).
   */
  default List<byte[]> getAll(String session, List<String> keys) {
    List<byte[]> values = new ArrayList<>(keys.size());
    for (String k : keys) {
      values.add(get(session, k));
    }
    return values;
  }

  boolean has(String session, String key);

  void delete(String session, String key);

  /** Every one of {@code keys}, as {@link #delete} each (a store may send them at once). */
  default void deleteAll(String session, Collection<String> keys) {
    keys.forEach(k -> delete(session, k));
  }

  /** Every key of the session. */
  Set<String> keys(String session);

  /** Bytes held for the session (for the checkpoint cost in the timings). */
  long bytes(String session);

  /** Removes the session's checkpoints (it ended). */
  void deleteSession(String session);

  /** Every session the store holds something of. */
  Set<String> sessions();
}
