package org.stormslam.core.map;

/**
 * A 32×32 block of occupancy accumulators in flat primitive arrays, the unit of sharing and of
 * transfer between tasks. Per cell: {@code visits} (beams that reached it), {@code hits} (beams
 * that ended in it), the mean hit point as a float offset from the cell's centre (small
 * magnitudes, so float keeps micrometre precision), and the derived {@link #isOccupied occupied}
 * bit that the scan matcher reads.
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

  private final long id;
  final int[] visits;
  final int[] hits;
  /** Mean hit offsets, interleaved (x, y) per cell: the matcher reads both together. */
  final float[] mean;
  /**
   * The matcher's view, a bit per cell (row y = bits 32y … 32y+31): set when the cell is
   * occupied. 128 bytes per patch, so a scan's worth of them stays in the L1 cache while the
   * hill climber scores the same neighbourhood a hundred times.
   */
  final long[] occupied;
  private boolean frozen;

  private static final int WORDS = CELLS / 64;

  Patch(long id) {
    this(id, new int[CELLS], new int[CELLS], new float[2 * CELLS], new long[WORDS]);
  }

  private Patch(long id, int[] visits, int[] hits, float[] mean, long[] occupied) {
    this.id = id;
    this.visits = visits;
    this.hits = hits;
    this.mean = mean;
    this.occupied = occupied;
  }

  /**
   * Rebuilds a patch received from elsewhere (arrays of {@link #CELLS} values, taken over, not
   * copied). The result is frozen: it was shared by being sent.
   */
  public static Patch of(long id, int[] visits, int[] hits, float[] meanX, float[] meanY) {
    if (visits.length != CELLS || hits.length != CELLS || meanX.length != CELLS
        || meanY.length != CELLS) {
      throw new IllegalArgumentException("a patch holds exactly " + CELLS + " cells");
    }
    for (int c = 0; c < CELLS; c++) {
      if (visits[c] < 0 || hits[c] < 0 || hits[c] > visits[c]) {
        throw new IllegalArgumentException("patch " + id + ": bad counts at cell " + c);
      }
    }
    float[] mean = new float[2 * CELLS];
    for (int c = 0; c < CELLS; c++) {
      mean[2 * c] = meanX[c];
      mean[2 * c + 1] = meanY[c];
    }
    Patch p = new Patch(id, visits, hits, mean, new long[WORDS]);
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
    return new Patch(newId, visits.clone(), hits.clone(), mean.clone(), occupied.clone());
  }

  /** Cell index within the patch of global cell (i, j). */
  public static int cellIndex(int i, int j) {
    return (i & MASK) | ((j & MASK) << BITS);
  }

  void addVisit(int c) {
    int v = ++visits[c];
    if (isOccupied(c)) { // a visit without a hit never raises the occupancy
      setOccupied(c, occupied(hits[c], v));
    }
  }

  /** A beam ended in cell c at offset (dx, dy) from the cell's centre. */
  void addHit(int c, float dx, float dy) {
    int v = ++visits[c];
    int n = ++hits[c];
    mean[2 * c] += (dx - mean[2 * c]) / n;
    mean[2 * c + 1] += (dy - mean[2 * c + 1]) / n;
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
    return visits[c];
  }

  public int hits(int c) {
    return hits[c];
  }

  public float meanX(int c) {
    return mean[2 * c];
  }

  public float meanY(int c) {
    return mean[2 * c + 1];
  }

  /** Copies of the raw arrays, for serialisers. */
  public int[] visitsCopy() {
    return visits.clone();
  }

  public int[] hitsCopy() {
    return hits.clone();
  }

  public float[] meanXCopy() {
    float[] out = new float[CELLS];
    for (int c = 0; c < CELLS; c++) {
      out[c] = mean[2 * c];
    }
    return out;
  }

  public float[] meanYCopy() {
    float[] out = new float[CELLS];
    for (int c = 0; c < CELLS; c++) {
      out[c] = mean[2 * c + 1];
    }
    return out;
  }
}
