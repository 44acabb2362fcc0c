package org.stormslam.core.map;

import java.util.Arrays;

/**
 * A 32×32 block of occupancy accumulators, the unit of sharing and of transfer between tasks.
 * Per cell: {@code visits} (beams that reached it), {@code hits} (beams that ended in it), the
 * mean hit point as a float offset from the cell's centre (small magnitudes, so float keeps
 * micrometre precision), and the derived {@link #isOccupied occupied} bit that the scan matcher
 * reads.
 *
 * <p>Storage is sparse where maps are: only the cells with a hit hold a hit count and a mean
 * point, packed in cell order (a cell's slot is the number of hit cells before it, a popcount),
 * and the visit counts exist only once a visit was not a hit — a particle's map registers hits
 * only, so its patches never hold them. A wall through a patch touches a few dozen of its 1024
 * cells: such a patch takes about 1 KB instead of 16 KB, and so does each copy-on-write copy,
 * which is what bounds the memory of many particles (see the README).
 *
 * <p>Sharing: a patch is mutable only until {@link #freeze() frozen}; a grid that wants to write
 * into a frozen patch writes into a fresh copy with a new id. So an id always names one fixed
 * content once the patch has been shared or exported, and a receiver that already holds that id
 * holds those cells.
 */
public final class Patch {

  public static final int BITS = 5;
  public static final int SIZE = 1 << BITS;
  public static final int MASK = SIZE - 1;
  public static final int CELLS = SIZE * SIZE;

  private static final int WORDS = CELLS / 64;
  /** Free slots a copy gets beyond its hit cells: a copy is made to be written to. */
  private static final int COPY_SLACK = 8;

  private final long id;
  /** Visits per cell; null while every visit was a hit (then visits equal hits). */
  private int[] visits;
  /** A bit per cell with at least one hit (row y = bits 32y … 32y+31). */
  private final long[] hitCells;
  /** Hit cells in the words before word w, so that {@link #slot} is one popcount. */
  private final short[] slotBase;
  /** Hit counts of the hit cells, by slot. */
  private int[] hits;
  /** Mean hit offsets of the hit cells, interleaved (x, y) by slot: read together. */
  float[] mean;
  private int hitCellCount;
  /**
   * The matcher's view, a bit per cell (row y = bits 32y … 32y+31): set when the cell is
   * occupied (which needs a hit, so occupied cells have a slot). 128 bytes per patch, so a
   * scan's worth of them stays in the L1 cache while the hill climber scores the same
   * neighbourhood a hundred times.
   */
  final long[] occupied;
  private boolean frozen;

  Patch(long id) {
    this(id, null, new long[WORDS], new short[WORDS], new int[COPY_SLACK],
        new float[2 * COPY_SLACK], 0, new long[WORDS]);
  }

  private Patch(long id, int[] visits, long[] hitCells, short[] slotBase, int[] hits,
      float[] mean, int hitCellCount, long[] occupied) {
    this.id = id;
    this.visits = visits;
    this.hitCells = hitCells;
    this.slotBase = slotBase;
    this.hits = hits;
    this.mean = mean;
    this.hitCellCount = hitCellCount;
    this.occupied = occupied;
  }

  /**
   * Rebuilds a patch received from elsewhere (dense arrays of {@link #CELLS} values; visits is
   * taken over, not copied, when it differs from hits). The result is frozen: it was shared by
   * being sent.
   */
  public static Patch of(long id, int[] visits, int[] hits, float[] meanX, float[] meanY) {
    if (visits.length != CELLS || hits.length != CELLS || meanX.length != CELLS
        || meanY.length != CELLS) {
      throw new IllegalArgumentException("a patch holds exactly " + CELLS + " cells");
    }
    boolean visitsAreHits = true;
    for (int c = 0; c < CELLS; c++) {
      if (visits[c] < 0 || hits[c] < 0 || hits[c] > visits[c]) {
        throw new IllegalArgumentException("patch " + id + ": bad counts at cell " + c);
      }
      if (hits[c] == 0 && (meanX[c] != 0 || meanY[c] != 0)) {
        throw new IllegalArgumentException("patch " + id + ": a mean hit point without hits at"
            + " cell " + c);
      }
      visitsAreHits &= visits[c] == hits[c];
    }
    Patch p = new Patch(id);
    for (int c = 0; c < CELLS; c++) {
      if (hits[c] > 0) {
        int k = p.insertHitCell(c);
        p.hits[k] = hits[c];
        p.mean[2 * k] = meanX[c];
        p.mean[2 * k + 1] = meanY[c];
      }
    }
    p.visits = visitsAreHits ? null : visits;
    for (int c = 0; c < CELLS; c++) {
      p.setOccupied(c, occupied(hits[c], visits[c]));
    }
    p.frozen = true;
    return p;
  }

  /**
   * Whether the matcher sees a cell as an obstacle: more than 10% of the beams that reached it
   * ended in it (GMapping's fullness threshold 0.1, hard-coded there too), tested as
   * 10·hits > visits — exact integer arithmetic where the reference compares a double with 0.1.
   */
  static boolean occupied(int hits, int visits) {
    return 10L * hits > visits;
  }

  Patch copy(long newId) {
    int room = hitCellCount + COPY_SLACK;
    return new Patch(newId, visits == null ? null : visits.clone(), hitCells.clone(),
        slotBase.clone(), Arrays.copyOf(hits, room), Arrays.copyOf(mean, 2 * room),
        hitCellCount, occupied.clone());
  }

  /** Whether cell c has a hit. */
  private boolean hasHit(int c) {
    return (hitCells[c >> 6] & (1L << c)) != 0;
  }

  /** The slot of cell c among the hit cells: how many hit cells come before it. */
  int slot(int c) {
    int w = c >> 6;
    return slotBase[w] + Long.bitCount(hitCells[w] & ((1L << c) - 1));
  }

  /** Gives cell c (without a hit so far) a zeroed slot, in cell order; returns it. */
  private int insertHitCell(int c) {
    int k = slot(c);
    if (hitCellCount == hits.length) {
      int room = hitCellCount + Math.max(COPY_SLACK, hitCellCount / 2);
      hits = Arrays.copyOf(hits, room);
      mean = Arrays.copyOf(mean, 2 * room);
    }
    System.arraycopy(hits, k, hits, k + 1, hitCellCount - k);
    System.arraycopy(mean, 2 * k, mean, 2 * k + 2, 2 * (hitCellCount - k));
    hits[k] = 0;
    mean[2 * k] = 0;
    mean[2 * k + 1] = 0;
    hitCells[c >> 6] |= 1L << c;
    for (int w = (c >> 6) + 1; w < WORDS; w++) {
      slotBase[w]++;
    }
    hitCellCount++;
    return k;
  }

  /** Cell index within the patch of global cell (i, j). */
  public static int cellIndex(int i, int j) {
    return (i & MASK) | ((j & MASK) << BITS);
  }

  void addVisit(int c) {
    if (visits == null) { // the first visit that is not a hit: from now on they differ
      visits = new int[CELLS];
      for (int h = 0; h < CELLS; h++) {
        visits[h] = hits(h);
      }
    }
    int v = ++visits[c];
    if (isOccupied(c)) { // a visit without a hit never raises the occupancy
      setOccupied(c, occupied(hits[slot(c)], v));
    }
  }

  /** A beam ended in cell c at offset (dx, dy) from the cell's centre. */
  void addHit(int c, float dx, float dy) {
    int k = hasHit(c) ? slot(c) : insertHitCell(c);
    int n = ++hits[k];
    int v = visits == null ? n : ++visits[c];
    mean[2 * k] += (dx - mean[2 * k]) / n;
    mean[2 * k + 1] += (dy - mean[2 * k + 1]) / n;
    setOccupied(c, occupied(n, v));
  }

  public long id() {
    return id;
  }

  public boolean frozen() {
    return frozen;
  }

  void freeze() {
    frozen = true;
  }

  /** Whether the matcher sees cell c as an obstacle. */
  public boolean isOccupied(int c) {
    return (occupied[c >> 6] & (1L << c)) != 0;
  }

  /** The occupied bits of row y (cells y·32 … y·32+31) in the low 32 bits. */
  long occupiedRow(int y) {
    return occupied[y >> 1] >>> ((y & 1) << 5);
  }

  private void setOccupied(int c, boolean on) {
    long bit = 1L << c;
    int w = c >> 6;
    occupied[w] = on ? occupied[w] | bit : occupied[w] & ~bit;
  }

  public int visits(int c) {
    return visits == null ? hits(c) : visits[c];
  }

  public int hits(int c) {
    return hasHit(c) ? hits[slot(c)] : 0;
  }

  public float meanX(int c) {
    return hasHit(c) ? mean[2 * slot(c)] : 0;
  }

  public float meanY(int c) {
    return hasHit(c) ? mean[2 * slot(c) + 1] : 0;
  }

  /** Cells with a hit (the slots in use). */
  public int hitCellCount() {
    return hitCellCount;
  }

  /** About how many bytes of heap this patch holds (arrays and headers, a 64-bit VM). */
  public long heapBytes() {
    long arrays = 16L * 5 + 8L * WORDS * 2 + 2L * WORDS + 4L * hits.length + 4L * mean.length;
    return 40 + arrays + (visits == null ? 0 : 16 + 4L * CELLS);
  }

  /** Dense copies (a value per cell), for serialisers. */
  public int[] visitsCopy() {
    return visits == null ? hitsCopy() : visits.clone();
  }

  public int[] hitsCopy() {
    int[] out = new int[CELLS];
    for (int c = 0; c < CELLS; c++) {
      out[c] = hits(c);
    }
    return out;
  }

  public float[] meanXCopy() {
    float[] out = new float[CELLS];
    for (int c = 0; c < CELLS; c++) {
      out[c] = meanX(c);
    }
    return out;
  }

  public float[] meanYCopy() {
    float[] out = new float[CELLS];
    for (int c = 0; c < CELLS; c++) {
      out[c] = meanY(c);
    }
    return out;
  }
}
