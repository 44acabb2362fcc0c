package org.stormslam.core.filter;

import java.util.ArrayList;
import java.util.List;
import java.util.concurrent.ExecutionException;
import java.util.concurrent.ExecutorService;
import java.util.concurrent.Executors;
import java.util.concurrent.Future;
import java.util.concurrent.atomic.AtomicInteger;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.map.PatchIds;
import org.stormslam.core.sensor.LaserReading;

/**
 * The update phase of a serial step on {@code threads} threads, the caller's among them. The
 * particles are cut into fixed chunks of consecutive global indices, each with its own
 * {@link ParticleUpdater} (a scan matcher belongs to one thread at a time) and its own patch id
 * namespace; the threads take the chunks in turn, so a slow particle does not hold the others
 * up. The updater's result does not depend on the partition (as the topology's tasks rely on),
 * so the particles come out bit for bit as on one thread, and the ids, allocated per chunk, do
 * not depend on which thread took a chunk. With one thread there is one chunk in namespace 0:
 * exactly the single-threaded core.
 *
 * <p>Particles share only frozen patches and immutable trajectory nodes, which the threads
 * read and never write (a write into a frozen patch copies it).
 */
final class ParallelUpdate implements AutoCloseable {

  /** Chunks per thread: enough to even out particles of unequal cost, few enough to be cheap. */
  private static final int CHUNKS_PER_THREAD = 4;

  private final int threads;
  private final ParticleUpdater[] updaters;
  private final int[][] indices;
  private final ExecutorService pool;

  ParallelUpdate(SlamConfig config, int threads) {
    if (threads < 1) {
      throw new IllegalArgumentException("threads must be at least 1, got " + threads);
    }
    int n = config.particles();
    this.threads = Math.min(threads, n);
    int chunks = this.threads == 1 ? 1 : Math.min(n, CHUNKS_PER_THREAD * this.threads);
    this.updaters = new ParticleUpdater[chunks];
    this.indices = new int[chunks][];
    for (int c = 0; c < chunks; c++) {
      updaters[c] = new ParticleUpdater(config, new PatchIds(c));
      int from = (int) ((long) n * c / chunks);
      int to = (int) ((long) n * (c + 1) / chunks);
      indices[c] = new int[to - from];
      for (int k = 0; k < indices[c].length; k++) {
        indices[c][k] = from + k;
      }
    }
    this.pool = this.threads == 1 ? null : Executors.newFixedThreadPool(this.threads - 1, r -> {
      Thread t = new Thread(r, "particle-update");
      t.setDaemon(true); // a processor that is never closed must not keep the JVM alive
      return t;
    });
  }

  /** {@link ParticleUpdater#update} over all {@code particles}; the work summed over chunks. */
  ParticleUpdater.Work update(long step, int readingIndex, LaserReading reading,
      Pose2D previousOdometry, Pose2D motionNoise, Particle[] particles) {
    AtomicInteger nextChunk = new AtomicInteger();
    ParticleUpdater.Work[] work = new ParticleUpdater.Work[updaters.length];
    Runnable worker = () -> {
      for (int c = nextChunk.getAndIncrement(); c < updaters.length;
          c = nextChunk.getAndIncrement()) {
        Particle[] chunk = new Particle[indices[c].length];
        for (int k = 0; k < chunk.length; k++) {
          chunk[k] = particles[indices[c][k]];
        }
        work[c] = updaters[c].update(step, readingIndex, reading, previousOdometry, motionNoise,
            indices[c], chunk);
      }
    };
    List<Future<?>> helpers = new ArrayList<>(threads - 1);
    for (int t = 1; t < threads; t++) {
      helpers.add(pool.submit(worker));
    }
    try {
      worker.run();
    } finally {
      for (Future<?> f : helpers) {
        await(f); // no helper may still be writing particles when this returns
      }
    }
    long evaluations = 0;
    long matchNanos = 0;
    long mapNanos = 0;
    for (ParticleUpdater.Work w : work) {
      evaluations += w.scoreEvaluations();
      matchNanos += w.scanMatchNanos();
      mapNanos += w.mapUpdateNanos();
    }
    return new ParticleUpdater.Work(evaluations, matchNanos, mapNanos);
  }

  private static void await(Future<?> f) {
    try {
      f.get();
    } catch (InterruptedException e) {
      Thread.currentThread().interrupt();
      throw new IllegalStateException("interrupted while particles were being updated", e);
    } catch (ExecutionException e) {
      if (e.getCause() instanceof RuntimeException r) {
        throw r;
      }
      if (e.getCause() instanceof Error err) {
        throw err;
      }
      throw new IllegalStateException(e.getCause());
    }
  }

  @Override
  public void close() {
    if (pool != null) {
      pool.shutdownNow();
    }
  }
}
