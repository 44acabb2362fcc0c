package org.stormslam.topology.checkpoint;

import java.util.Map;
import java.util.Set;
import java.util.concurrent.ConcurrentHashMap;
import java.util.concurrent.atomic.AtomicLong;

/**
 * A {@link CheckpointStore} in the JVM's memory, shared by every bolt of the JVM: outlives a
 * bolt (a task that went silent, a resampler restarted on the same worker) but not the worker
 * — enough for local mode, where the whole topology is one JVM. A cluster needs a store of its
 * own process.
 */
public final class InMemoryCheckpointStore implements CheckpointStore {

  /** The one store of this JVM. */
  public static final InMemoryCheckpointStore JVM = new InMemoryCheckpointStore();

  private final Map<String, Map<String, byte[]>> sessions = new ConcurrentHashMap<>();
  private final Map<String, AtomicLong> sizes = new ConcurrentHashMap<>();

  @Override
  public void put(String session, String key, byte[] value) {
    byte[] old = sessions.computeIfAbsent(session, s -> new ConcurrentHashMap<>())
        .put(key, value.clone());
    sizes.computeIfAbsent(session, s -> new AtomicLong())
        .addAndGet(value.length - (old == null ? 0 : old.length));
  }

  @Override
  public byte[] get(String session, String key) {
    byte[] v = sessions.getOrDefault(session, Map.of()).get(key);
    return v == null ? null : v.clone();
  }

  @Override
  public boolean has(String session, String key) {
    return sessions.getOrDefault(session, Map.of()).containsKey(key);
  }

  @Override
  public void delete(String session, String key) {
    byte[] old = sessions.getOrDefault(session, Map.of()).remove(key);
    if (old != null) {
      sizes.get(session).addAndGet(-old.length);
    }
  }

  @Override
  public Set<String> keys(String session) {
    return Set.copyOf(sessions.getOrDefault(session, Map.of()).keySet());
  }

  @Override
  public long bytes(String session) {
    AtomicLong n = sizes.get(session);
    return n == null ? 0 : n.get();
  }

  @Override
  public Set<String> sessions() {
    return Set.copyOf(sessions.keySet());
  }

  @Override
  public void deleteSession(String session) {
    sessions.remove(session);
    sizes.remove(session);
  }
}
