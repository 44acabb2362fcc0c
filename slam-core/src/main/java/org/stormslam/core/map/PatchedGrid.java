package org.stormslam.core.map;

import java.util.ArrayList;
import java.util.List;

/**
 * One particle's occupancy accumulators: a window of {@link Patch}es on a world-anchored lattice
 * (global cell (i, j) covers x in [i·delta, (i+1)·delta), likewise y; patch (pi, pj) holds cells
 * with i >> 5 == pi). Every grid of a run shares the lattice, so patches are comparable and
 * transferable between particles and tasks.
 *
 * <p>Patches are allocated on first write; the window grows (by about 10 m, GMapping's
 * enlargeStep) when a write falls outside it. Reads outside the window or in an unallocated
 * patch see unknown cells. Not thread-safe: a grid belongs to one particle on one thread.
 */
public final class PatchedGrid {

  private static final double ENLARGE_STEP_METRES = 10.0;

  private final double delta;
  private final double invDelta;
  private final int margin;
  private int minPi;
  private int minPj;
  private int widthP;
  private int heightP;
  private Patch[] patches;
  private long writes;

  /** An empty grid whose initial window covers [xmin, xmax] × [ymin, ymax]. */
  public PatchedGrid(double delta, double xmin, double ymin, double xmax, double ymax) {
    this.delta = delta;
    this.invDelta = 1.0 / delta;
    this.margin = Math.max(1, (int) Math.ceil(ENLARGE_STEP_METRES / (Patch.SIZE * delta)));
    this.minPi = patchOf(cellOf(xmin));
    this.minPj = patchOf(cellOf(ymin));
    this.widthP = patchOf(cellOf(xmax)) - minPi + 1;
    this.heightP = patchOf(cellOf(ymax)) - minPj + 1;
    this.patches = new Patch[widthP * heightP];
  }

  private PatchedGrid(PatchedGrid other) {
    this.delta = other.delta;
    this.invDelta = other.invDelta;
    this.margin = other.margin;
    this.minPi = other.minPi;
    this.minPj = other.minPj;
    this.widthP = other.widthP;
    this.heightP = other.heightP;
    this.patches = other.patches.clone();
  }

  public double delta() {
    return delta;
  }

  /** Global cell index of a world coordinate (floor(v / delta)). */
  public int cellOf(double v) {
    double s = v * invDelta;
    int i = (int) s;
    return s < i ? i - 1 : i;
  }

  public static int patchOf(int cell) {
    return cell >> Patch.BITS;
  }

  /** World coordinate of the centre of global cell i. */
  public double cellCentre(int i) {
    return (i + 0.5) * delta;
  }

  /** The patch holding global cell (i, j), or null when none is allocated there. */
  public Patch patchAt(int i, int j) {
    int pi = (i >> Patch.BITS) - minPi;
    int pj = (j >> Patch.BITS) - minPj;
    if (pi < 0 || pj < 0 || pi >= widthP || pj >= heightP) {
      return null;
    }
    return patches[pj * widthP + pi];
  }

  /** Whether the matcher sees cell (i, j) as an obstacle (unknown cells are not). */
  public boolean occupied(int i, int j) {
    Patch p = patchAt(i, j);
    return p != null && p.isOccupied(Patch.cellIndex(i, j));
  }

  /**
   * The patch holding global cell (i, j), ready to be written: allocated if missing, copied
   * (with a new id from {@code ids}) if frozen, the window grown if needed.
   */
  public Patch patchForWrite(int i, int j, PatchIds ids) {
    writes++;
    int pi = i >> Patch.BITS;
    int pj = j >> Patch.BITS;
    if (pi < minPi || pj < minPj || pi >= minPi + widthP || pj >= minPj + heightP) {
      growToInclude(pi, pj);
    }
    int k = (pj - minPj) * widthP + (pi - minPi);
    Patch p = patches[k];
    if (p == null) {
      p = new Patch(ids.next());
      patches[k] = p;
    } else if (p.frozen()) {
      p = p.copy(ids.next());
      patches[k] = p;
    }
    return p;
  }

  private void growToInclude(int pi, int pj) {
    int newMinPi = Math.min(minPi, pi - margin);
    int newMinPj = Math.min(minPj, pj - margin);
    int newMaxPi = Math.max(minPi + widthP - 1, pi + margin);
    int newMaxPj = Math.max(minPj + heightP - 1, pj + margin);
    int newW = newMaxPi - newMinPi + 1;
    int newH = newMaxPj - newMinPj + 1;
    Patch[] grown = new Patch[newW * newH];
    for (int y = 0; y < heightP; y++) {
      System.arraycopy(
          patches, y * widthP, grown, (y + minPj - newMinPj) * newW + (minPi - newMinPi), widthP);
    }
    minPi = newMinPi;
    minPj = newMinPj;
    widthP = newW;
    heightP = newH;
    patches = grown;
  }

  /** Length of the window's patch-reference array (allocated or not): its memory. */
  public int windowPatches() {
    return patches.length;
  }

  /** A beam ended at world point (x, y), inside cell (i, j) = (cellOf(x), cellOf(y)). */
  public void addHit(int i, int j, double x, double y, PatchIds ids) {
    patchForWrite(i, j, ids)
        .addHit(
            Patch.cellIndex(i, j), (float) (x - cellCentre(i)), (float) (y - cellCentre(j)));
  }

  /**
   * A copy for a resampled particle: both grids then share every patch, frozen, and each copies
   * a patch on its first write to it (copy-on-write: this costs pointers, not cells).
   */
  public PatchedGrid share() {
    for (Patch p : patches) {
      if (p != null) {
        p.freeze();
      }
    }
    return new PatchedGrid(this);
  }

  /**
   * The scan matcher's correspondence candidates: the occupied cells of the (2·kernel+1)²
   * window around global cell (gi, gj), each as its cell's centre and its mean hit point's
   * offset from that centre, (cx, mx, cy, my), written to {@code out} from {@code at}; returns
   * how many (at most (2·kernel+1)²). The squared distance from a point (px, py) to one is
   * ((px − cx) − mx)² + ((py − cy) − my)², in that order of operations. Allocation-free: row by
   * row, each row's run of cells split at patch borders and read in the occupancy bits of its
   * patch, looked up once per run — the same candidates as looking at every cell on its own.
   */
  public int occupiedNeighbours(int gi, int gj, int kernel, double[] out, int at) {
    int ci = gi & Patch.MASK;
    int cj = gj & Patch.MASK;
    if (ci >= kernel && cj >= kernel && ci + kernel <= Patch.MASK && cj + kernel <= Patch.MASK) {
      return occupiedNeighboursInOnePatch(gi, gj, kernel, out, at);
    }
    int n = 0;
    for (int j = gj - kernel; j <= gj + kernel; j++) {
      int y = j & Patch.MASK;
      double cy = cellCentre(j);
      for (int i = gi - kernel; i <= gi + kernel; ) {
        int runEnd = Math.min(gi + kernel, i | Patch.MASK); // the last cell of this patch's run
        Patch p = patchAt(i, j);
        if (p != null) {
          int li = i & Patch.MASK;
          int runMask = (int) ((1L << (runEnd - i + 1)) - 1);
          int bits = (int) (p.occupiedRow(y) >>> li) & runMask;
          while (bits != 0) {
            int dx = Integer.numberOfTrailingZeros(bits);
            bits &= bits - 1;
            int k = 2 * p.slot((li + dx) | (y << Patch.BITS));
            int o = at + 4 * n++;
            out[o] = cellCentre(i + dx);
            out[o + 1] = p.mean[k];
            out[o + 2] = cy;
            out[o + 3] = p.mean[k + 1];
          }
        }
        i = runEnd + 1;
      }
    }
    return n;
  }

  /** {@link #occupiedNeighbours} for a window inside one patch (most are): one lookup. */
  private int occupiedNeighboursInOnePatch(int gi, int gj, int kernel, double[] out, int at) {
    Patch p = patchAt(gi, gj);
    if (p == null) {
      return 0;
    }
    int li = (gi & Patch.MASK) - kernel;
    int window = (1 << (2 * kernel + 1)) - 1;
    int n = 0;
    for (int j = gj - kernel; j <= gj + kernel; j++) {
      int y = j & Patch.MASK;
      int bits = (int) (p.occupiedRow(y) >>> li) & window;
      while (bits != 0) {
        int dx = Integer.numberOfTrailingZeros(bits);
        bits &= bits - 1;
        int k = 2 * p.slot((li + dx) | (y << Patch.BITS));
        int o = at + 4 * n++;
        out[o] = cellCentre(gi - kernel + dx);
        out[o + 1] = p.mean[k];
        out[o + 2] = cellCentre(j);
        out[o + 3] = p.mean[k + 1];
      }
    }
    return n;
  }

  /**
   * How many times this grid has been opened for writing: what the matcher's memory of the
   * grid's correspondence candidates is valid for (every write goes through
   * {@link #patchForWrite}).
   */
  public long writes() {
    return writes;
  }

  /** A patch and its lattice coordinates, for export. */
  public record PlacedPatch(int pi, int pj, Patch patch) {}

  /**
   * Every allocated patch, frozen (exporting shares them), in a fixed order (by pj, then pi).
   * Together with {@link #fromPatches} this moves a particle's map to another task.
   */
  public List<PlacedPatch> export() {
    List<PlacedPatch> out = placedPatches();
    for (PlacedPatch pp : out) {
      pp.patch().freeze();
    }
    return out;
  }

  /** The ids of the allocated patches, in {@link #export()} order (nothing is frozen). */
  public long[] patchIds() {
    int n = 0;
    for (Patch p : patches) {
      n += p == null ? 0 : 1;
    }
    long[] ids = new long[n];
    int k = 0;
    for (Patch p : patches) {
      if (p != null) {
        ids[k++] = p.id();
      }
    }
    return ids;
  }

  /**
   * Every allocated patch in {@link #export()} order, left as they are (not frozen): for
   * looking at ids and contents only. A patch that is to appear in another grid must go
   * through {@link #export()} or {@link #fromPatches}, which freeze it.
   */
  public List<PlacedPatch> placedPatches() {
    List<PlacedPatch> out = new ArrayList<>();
    for (int y = 0; y < heightP; y++) {
      for (int x = 0; x < widthP; x++) {
        Patch p = patches[y * widthP + x];
        if (p != null) {
          out.add(new PlacedPatch(x + minPi, y + minPj, p));
        }
      }
    }
    return out;
  }

  /** Rebuilds a grid from exported patches (frozen; shared with whoever else holds them). */
  public static PatchedGrid fromPatches(
      double delta, double xmin, double ymin, double xmax, double ymax, List<PlacedPatch> ps) {
    PatchedGrid g = new PatchedGrid(delta, xmin, ymin, xmax, ymax);
    for (PlacedPatch pp : ps) {
      if (pp.pi() < g.minPi || pp.pj() < g.minPj || pp.pi() >= g.minPi + g.widthP
          || pp.pj() >= g.minPj + g.heightP) {
        g.growToInclude(pp.pi(), pp.pj());
      }
      pp.patch().freeze();
      g.patches[(pp.pj() - g.minPj) * g.widthP + (pp.pi() - g.minPi)] = pp.patch();
    }
    return g;
  }

  /**
   * Renders the map a person sees: the bounding box of allocated patches, a cell unknown when
   * never visited, occupied when hits/visits exceeds {@code occThresh}, else free.
   */
  public OccupancyMap render(double occThresh) {
    int loX = Integer.MAX_VALUE;
    int loY = Integer.MAX_VALUE;
    int hiX = Integer.MIN_VALUE;
    int hiY = Integer.MIN_VALUE;
    for (int y = 0; y < heightP; y++) {
      for (int x = 0; x < widthP; x++) {
        if (patches[y * widthP + x] != null) {
          loX = Math.min(loX, x);
          hiX = Math.max(hiX, x);
          loY = Math.min(loY, y);
          hiY = Math.max(hiY, y);
        }
      }
    }
    if (loX > hiX) {
      return new OccupancyMap(0, 0, delta, 0, 0, new byte[0]);
    }
    int w = (hiX - loX + 1) * Patch.SIZE;
    int h = (hiY - loY + 1) * Patch.SIZE;
    byte[] cells = new byte[w * h];
    java.util.Arrays.fill(cells, OccupancyMap.UNKNOWN);
    for (int py = loY; py <= hiY; py++) {
      for (int px = loX; px <= hiX; px++) {
        Patch p = patches[py * widthP + px];
        if (p == null) {
          continue;
        }
        for (int c = 0; c < Patch.CELLS; c++) {
          int v = p.visits(c);
          if (v > 0) {
            int ci = (px - loX) * Patch.SIZE + (c & Patch.MASK);
            int cj = (py - loY) * Patch.SIZE + (c >> Patch.BITS);
            cells[cj * w + ci] =
                (double) p.hits(c) / v > occThresh ? OccupancyMap.OCCUPIED : OccupancyMap.FREE;
          }
        }
      }
    }
    double originX = ((loX + minPi) << Patch.BITS) * delta;
    double originY = ((loY + minPj) << Patch.BITS) * delta;
    return new OccupancyMap(w, h, delta, originX, originY, cells);
  }
}
