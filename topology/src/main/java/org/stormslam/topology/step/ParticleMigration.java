package org.stormslam.topology.step;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.KryoException;
import java.util.ArrayList;
import java.util.HashMap;
import java.util.HashSet;
import java.util.List;
import java.util.Map;
import java.util.Set;
import java.util.concurrent.BlockingQueue;
import java.util.concurrent.TimeUnit;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.Particle;
import org.stormslam.core.filter.ParticleValue;
import org.stormslam.core.map.PatchedGrid.PlacedPatch;
import org.stormslam.topology.broker.TransportException;
import org.stormslam.topology.kryo.SlamKryo;
import org.stormslam.topology.messages.AssignmentMessage;
import org.stormslam.topology.messages.MapTransferMessage;
import org.stormslam.topology.messages.ParticleValuesMessage;
import org.stormslam.topology.messages.RewindMessage;

/**
 * A task's part in one step's reassignment: wait for the resampler's assignment, send the maps
 * of its particles that move to their new tasks (only the patches the destination lacks), take
 * in the values (from the resampler) and maps (from their old tasks) of the particles that move
 * here, and leave with the new partition.
 *
 * <p>The assignment is awaited for two step timeouts (the resampler gives up on silent tasks
 * after one, and still assigns); the maps and values moving in, for one more. Recovery on
 * timeout: without the assignment the task keeps its particles as they are; a particle that was
 * to move in but did not arrive is replaced by a copy of the heaviest particle the task has
 * (both counted and logged), so the task always leaves the step with its share of particles.
 */
final class ParticleMigration {

  private static final Logger LOG = LoggerFactory.getLogger(ParticleMigration.class);

  /**
   * What the task did: bytes of maps sent, and whether the step went as assigned; or, instead
   * of an assignment, the resampler's order to go back to a checkpoint.
   */
  record Result(long bytesSent, boolean completed, RewindMessage rewind) {}

  private final TaskPartition p;
  private final SlamConfig config;
  private final Kryo kryo;

  ParticleMigration(TaskPartition partition) {
    this.p = partition;
    this.config = partition.config;
    this.kryo = partition.kryo;
  }

  Result run(long step) {
    long timeout = p.timeout.toNanos();
    Object answer = awaitAssignment(step, System.nanoTime() + 2 * timeout);
    long deadline = System.nanoTime() + timeout;
    if (answer == null) {
      p.events.count("timeouts");
      LOG.warn("task {}: no assignment for step {} of {} within {}: particles kept",
          p.taskId, step, p.session, p.timeout);
      return new Result(0, false, null);
    }
    if (answer instanceof RewindMessage r) {
      return new Result(0, false, r);
    }
    AssignmentMessage a = (AssignmentMessage) answer;
    if (!a.resampled()) {
      return new Result(0, true, null);
    }
    int[] taskOf = a.taskOfParticle();
    int[] parentOf = a.parentOfParticle();
    Map<Integer, Integer> localOf = new HashMap<>();
    for (int k = 0; k < p.indices.length; k++) {
      localOf.put(p.indices[k], k);
    }
    int[] descendants = new int[config.particles()];
    for (int parent : parentOf) {
      descendants[parent]++;
    }
    long bytesSent = 0;
    boolean completed = true;
    Map<Integer, List<PlacedPatch>> exported = new HashMap<>();
    List<Integer> mine = new ArrayList<>();
    Set<Integer> incoming = new HashSet<>();
    for (int j = 0; j < taskOf.length; j++) {
      Integer local = localOf.get(parentOf[j]);
      if (taskOf[j] == p.taskId) {
        mine.add(j);
        if (local == null) {
          incoming.add(j);
        }
      } else if (local != null) {
        List<PlacedPatch> patches = exported.computeIfAbsent(parentOf[j],
            k -> p.particles[local].grid().export());
        try {
          bytesSent += sendMap(step, taskOf[j], j, patches, a.missingPatches(j));
        } catch (TransportException e) {
          completed = false;
          LOG.warn("task {}: map of particle {} to task {} not sent: {}",
              p.taskId, j, taskOf[j], e.getMessage());
        }
      }
    }
    Map<Integer, ParticleValue> values = new HashMap<>();
    Map<Integer, MapTransferMessage> maps = new HashMap<>();
    awaitIncoming(step, incoming, values, maps, deadline);
    Map<Long, PlacedPatch> held = incoming.isEmpty() ? Map.of() : heldPatches();
    int[] indices = new int[mine.size()];
    Particle[] particles = new Particle[mine.size()];
    List<Integer> substitutes = new ArrayList<>();
    for (int k = 0; k < indices.length; k++) {
      int j = mine.get(k);
      indices[k] = j;
      Integer local = localOf.get(parentOf[j]);
      if (local != null) {
        particles[k] = p.particles[local].descendant(
            descendants[parentOf[j]] == 1 && !exported.containsKey(parentOf[j]));
      } else if (values.containsKey(j) && maps.containsKey(j)) {
        particles[k] = arrived(values.get(j), maps.get(j), held);
      }
      if (particles[k] == null) {
        substitutes.add(k);
      }
    }
    if (!substitutes.isEmpty()) {
      completed = false;
      substitute(step, indices, particles, substitutes);
    }
    p.indices = indices;
    p.particles = particles;
    return new Result(bytesSent, completed, null);
  }

  /** The step's {@link AssignmentMessage}, a {@link RewindMessage} instead, or null. */
  private Object awaitAssignment(long step, long deadline) {
    while (true) {
      byte[] bytes = poll(p.assignments, deadline);
      if (bytes == null) {
        return null;
      }
      try {
        Object o = SlamKryo.decode(kryo, bytes, Object.class);
        if (o instanceof AssignmentMessage a && a.session().equals(p.session)
            && a.step() == step) {
          return a;
        }
        if (o instanceof RewindMessage r && r.session().equals(p.session)
            && r.abortedStep() == step) {
          return r;
        }
        p.events.count("stale");
      } catch (KryoException e) {
        p.events.count("undecodable");
        LOG.warn("task {}: undecodable assignment: {}", p.taskId, e.getMessage());
      }
    }
  }

  private long sendMap(long step, int destination, int j, List<PlacedPatch> patches,
      long[] missing) throws TransportException {
    Set<Long> wanted = new HashSet<>();
    for (long id : missing) {
      wanted.add(id);
    }
    List<PlacedPatch> send = new ArrayList<>();
    long[] all = new long[patches.size()];
    for (int k = 0; k < all.length; k++) {
      PlacedPatch pp = patches.get(k);
      all[k] = pp.patch().id();
      if (wanted.contains(all[k])) {
        send.add(pp);
      }
    }
    byte[] bytes = SlamKryo.encode(kryo,
        new MapTransferMessage(p.session, step, destination, j, send, all));
    p.transport.sendToTask(destination, bytes);
    return bytes.length;
  }

  /** Waits for the values (from the resampler) and maps (from their tasks) of {@code incoming}. */
  private void awaitIncoming(long step, Set<Integer> incoming, Map<Integer, ParticleValue> values,
      Map<Integer, MapTransferMessage> maps, long deadline) {
    while (values.size() + maps.size() < 2 * incoming.size()) {
      byte[] bytes = poll(p.inbox, deadline);
      if (bytes == null) {
        return;
      }
      Object o;
      try {
        // the inbox carries two types: decode with the same checks, then tell them apart
        o = SlamKryo.decode(kryo, bytes, Object.class);
      } catch (KryoException e) {
        p.events.count("undecodable");
        LOG.warn("task {}: undecodable message: {}", p.taskId, e.getMessage());
        continue;
      }
      if (o instanceof MapTransferMessage t && t.session().equals(p.session)
          && t.step() == step && t.destinationTask() == p.taskId
          && incoming.contains(t.particleIndex())) {
        maps.putIfAbsent(t.particleIndex(), t);
      } else if (o instanceof ParticleValuesMessage v && v.session().equals(p.session)
          && v.step() == step && v.taskId() == p.taskId) {
        for (ParticleValue value : v.values()) {
          if (incoming.contains(value.index())) {
            values.putIfAbsent(value.index(), value);
          }
        }
      } else {
        p.events.count("stale");
      }
    }
  }

  /** Every patch this task's particles hold now, by id. */
  private Map<Long, PlacedPatch> heldPatches() {
    Map<Long, PlacedPatch> held = new HashMap<>();
    for (Particle particle : p.particles) {
      for (PlacedPatch pp : particle.grid().placedPatches()) {
        held.putIfAbsent(pp.patch().id(), pp);
      }
    }
    return held;
  }

  /** The particle that moved in, or null when its map cannot be completed here. */
  private Particle arrived(ParticleValue v, MapTransferMessage m, Map<Long, PlacedPatch> held) {
    // a particle moves only after resampling: its log-weight starts again
    return p.rebuild(new ParticleValue(v.index(), v.pose(), 0, v.weightSum(), v.node()), m, held);
  }

  private void substitute(long step, int[] indices, Particle[] particles, List<Integer> missing) {
    Particle heaviest = null;
    for (Particle particle : particles) {
      if (particle != null && (heaviest == null || particle.weightSum() > heaviest.weightSum())) {
        heaviest = particle;
      }
    }
    for (Particle particle : p.particles) {
      if (heaviest == null || particle.weightSum() > heaviest.weightSum()) {
        heaviest = particle;
      }
    }
    for (int k : missing) {
      p.events.count("substituted");
      LOG.warn("task {}: particle {} did not arrive for step {} of {}: substituted",
          p.taskId, indices[k], step, p.session);
      particles[k] = heaviest.descendant(false);
    }
  }

  private static byte[] poll(BlockingQueue<byte[]> queue, long deadline) {
    long wait = deadline - System.nanoTime();
    try {
      return wait <= 0 ? queue.poll() : queue.poll(wait, TimeUnit.NANOSECONDS);
    } catch (InterruptedException e) {
      Thread.currentThread().interrupt();
      return null;
    }
  }
}
