package org.stormslam.core.matching;

import java.util.Arrays;
import org.stormslam.core.map.PatchedGrid;
import org.stormslam.core.sensor.BeamSet;

/**
 * A beam's correspondence — the squared distance from its endpoint to the nearest mean hit
 * point among the occupied cells of the (2·kernelSize+1)² window around the endpoint's cell —
 * with the window's candidates remembered per beam.
 *
 * <p>Why: the hill climber scores one particle's map about a hundred times per reading at
 * poses a few centimetres and hundredths of a radian apart, so most beams end in the cell they
 * ended in at the previous call, and looking the window up again (patch, occupancy rows, slots,
 * means) was most of the filter's time. Each beam keeps its last four windows (the climber's
 * moves either side of a pose send a beam to the neighbouring cells and back; on ACES 68% of
 * the lookups find their window remembered, against 57% with two and 74% with eight), the one
 * used last looked at first. The distances are computed from the remembered candidates with
 * the same operations as from the map, so the result is the same, bit for bit.
 *
 * <p>Valid for one grid, one beam set and the grid's {@link PatchedGrid#writes() writes}:
 * {@link #use} forgets everything when any of them changes. One thread.
 */
final class Correspondences {

  /** Returned for a beam whose window holds no occupied cell. */
  static final double NONE = Double.POSITIVE_INFINITY;

  /** Windows remembered per beam. */
  private static final int WAYS = 4;
  /**
   * The key of no window: that of cell (−2³¹, −2³¹), kilometres beyond any map (maxMapExtent),
   * where a window has no candidates — and a forgotten way has none either (count 0).
   */
  private static final long EMPTY = key(Integer.MIN_VALUE, Integer.MIN_VALUE);

  private final int kernel;
  /** Doubles per remembered window: four per candidate, (2·kernel+1)² candidates at most. */
  private final int stride;

  private PatchedGrid grid;
  private BeamSet beams;
  private long writes;

  /** Per beam and way (index b·WAYS + w): the window's cell and how many candidates it has. */
  private long[] keys = new long[0];
  private int[] count = new int[0];
  /** Per beam: the way used last (looked at first), and the way to replace next. */
  private byte[] last = new byte[0];
  private byte[] next = new byte[0];
  /** Candidates (cx, mx, cy, my) of each beam's windows, {@link #stride} doubles per way. */
  private double[] candidates = new double[0];

  Correspondences(int kernel) {
    this.kernel = kernel;
    int side = 2 * kernel + 1;
    this.stride = 4 * side * side;
  }

  private static long key(int gi, int gj) {
    return ((long) gi << 32) | (gj & 0xffffffffL);
  }

  /** Makes the next calls of {@link #squaredDistance} answer for {@code grid} and {@code beams}. */
  void use(PatchedGrid grid, BeamSet beams) {
    if (grid == this.grid && beams == this.beams && grid.writes() == writes) {
      return;
    }
    this.grid = grid;
    this.beams = beams;
    this.writes = grid.writes();
    int n = beams.matchedBeams();
    if (last.length < n) {
      keys = new long[WAYS * n];
      count = new int[WAYS * n];
      last = new byte[n];
      next = new byte[n];
      candidates = new double[WAYS * n * stride];
    }
    Arrays.fill(keys, 0, WAYS * n, EMPTY);
    Arrays.fill(count, 0, WAYS * n, 0);
  }

  /** Beam b's correspondence for its endpoint at world point (px, py), or {@link #NONE}. */
  double squaredDistance(int b, double px, double py) {
    int gi = grid.cellOf(px);
    int gj = grid.cellOf(py);
    long key = key(gi, gj);
    int base = WAYS * b;
    int way = base + last[b];
    if (keys[way] != key) {
      way = base;
      while (way < base + WAYS && keys[way] != key) {
        way++;
      }
      if (way == base + WAYS) { // not remembered: look it up, in place of the oldest window
        way = base + next[b];
        next[b] = (byte) ((next[b] + 1) % WAYS);
        keys[way] = key;
        count[way] = grid.occupiedNeighbours(gi, gj, kernel, candidates, way * stride);
      }
      last[b] = (byte) (way - base);
    }
    double best = NONE;
    for (int o = way * stride, end = o + 4 * count[way]; o < end; o += 4) {
      double mx = px - candidates[o] - candidates[o + 1];
      double my = py - candidates[o + 2] - candidates[o + 3];
      double d2 = mx * mx + my * my;
      if (d2 < best) {
        best = d2;
      }
    }
    return best;
  }
}
