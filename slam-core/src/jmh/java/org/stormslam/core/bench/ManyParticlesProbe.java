package org.stormslam.core.bench;

import java.nio.file.Path;
import java.util.Collections;
import java.util.IdentityHashMap;
import java.util.List;
import java.util.Locale;
import java.util.Set;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.config.SlamConfigLoader;
import org.stormslam.core.eval.RelationsMetric;
import org.stormslam.core.filter.Particle;
import org.stormslam.core.filter.SlamProcessor;
import org.stormslam.core.filter.TrajectoryNode;
import org.stormslam.core.input.LogReaders;
import org.stormslam.core.map.PatchedGrid;
import org.stormslam.core.sensor.LaserReading;

/**
 * Where the memory of a many-particle run goes: the serial core over a whole log, and every
 * {@code EVERY} processed readings a row with the mean ms per processed reading since the last
 * row, the heap in use right after a full GC, the distinct map patches all particles hold
 * together (shared ones once) and their bytes, the patch-reference windows of the grids, and
 * the distinct trajectory nodes; at the end the accuracy on a relations file, if one is given.
 *
 * <p>Arguments: {@code DATA_FILE CONFIG_YAML|ros PARTICLES SEED THREADS EVERY [RELATIONS]}; see
 * tools/bench-particles.sh.
 */
public final class ManyParticlesProbe {

  public static void main(String[] args) throws Exception {
    Path data = Path.of(args[0]);
    SlamConfig base = args[1].equals("ros")
        ? SlamConfig.defaults() : SlamConfigLoader.load(Path.of(args[1]));
    SlamConfig config = base.with(Parameter.particles, Integer.parseInt(args[2]))
        .with(Parameter.seed, Long.parseLong(args[3]));
    int threads = Integer.parseInt(args[4]);
    int every = Integer.parseInt(args[5]);
    List<LaserReading> readings = LogReaders.read(data);
    System.out.printf(Locale.ROOT, "# %s: %d readings, %d particles, seed %d, %d threads, "
        + "max heap %d MB%n", data.getFileName(), readings.size(), config.particles(),
        config.seed(), threads, Runtime.getRuntime().maxMemory() >> 20);
    System.out.println("step,reading,ms_per_step,heap_after_gc_mb,distinct_patches,patch_mb,"
        + "window_mb,trajectory_nodes");
    try (SlamProcessor p = new SlamProcessor(config, threads)) {
      double ms = 0;
      int steps = 0;
      for (LaserReading r : readings) {
        var step = p.process(r);
        if (step.isEmpty()) {
          continue;
        }
        ms += step.get().report().totalMs();
        steps++;
        if (p.steps() % every == 0) {
          row(p, step.get().report().readingIndex(), ms / steps);
          ms = 0;
          steps = 0;
        }
      }
      row(p, readings.size() - 1, steps == 0 ? 0 : ms / steps);
      if (args.length > 6) {
        System.out.println("# " + RelationsMetric.evaluate(p.trajectory(), Path.of(args[6]))
            .format());
      }
    }
  }

  private static void row(SlamProcessor p, int reading, double msPerStep) {
    Set<Object> patches = Collections.newSetFromMap(new IdentityHashMap<>());
    Set<TrajectoryNode> nodes = Collections.newSetFromMap(new IdentityHashMap<>());
    long patchBytes = 0;
    long windowBytes = 0;
    for (Particle q : p.particles()) {
      for (PatchedGrid.PlacedPatch pp : q.grid().placedPatches()) {
        if (patches.add(pp.patch())) {
          patchBytes += pp.patch().heapBytes();
        }
      }
      windowBytes += 16 + 4L * q.grid().windowPatches();
      TrajectoryNode n = q.node();
      while (n != null && nodes.add(n)) { // down the lineage to the first node already counted
        n = n.parent();
      }
    }
    System.gc();
    Runtime rt = Runtime.getRuntime();
    long heap = rt.totalMemory() - rt.freeMemory();
    System.out.printf(Locale.ROOT, "%d,%d,%.1f,%d,%d,%.1f,%.1f,%d%n", p.steps(), reading,
        msPerStep, heap >> 20, patches.size(), patchBytes / 1048576.0, windowBytes / 1048576.0,
        nodes.size());
  }
}
