package org.stormslam.topology.checkpoint;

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

  /** The value, or null when there is none. */
  byte[] get(String session, String key);

  boolean has(String session, String key);

  void delete(String session, String key);

  /** Every key of the session. */
  Set<String> keys(String session);

  /** Bytes held for the session (for the checkpoint cost in the timings). */
  long bytes(String session);

  /** Removes the session's checkpoints (it ended). */
  void deleteSession(String session);
}
