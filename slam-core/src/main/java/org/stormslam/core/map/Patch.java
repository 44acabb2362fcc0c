package org.stormslam.core.map;

/**
 * A 32×32 block of occupancy accumulators in flat primitive arrays, the unit of sharing and of
 * transfer between tasks. Per cell: {@code visits} (beams that reached it), {@code hits} (beams
 * that ended in it), the mean hit point as a float offset from the cell's centre (small
 * magnitudes, so float keeps micrometre precision), and the derived {@link #state} that the
 * scan matcher reads.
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

  /*
   * GMapping's fullness threshold of the scan matcher (hard-coded there too) is 0.1: a cell is
   * an obstacle for matching when more than 10% of the beams that reached it ended in it.
   */

  /** Occupancy hits/visits below the fullness threshold, or never visited (GMapping: -1). */
  public static final byte FREE = 0;
  /** Occupancy above the fullness threshold. */
  public static final byte OCCUPIED = 1;
  /** Occupancy exactly at the threshold: neither occupied nor free. */
  public static final byte AT_THRESHOLD = 2;

  private final long id;
  final int[] visits;
  final int[] hits;
  /** Mean hit offsets, interleaved (x, y) per cell: the matcher reads both together. */
  final float[] mean;
  /**
   * The matcher's state as two bit sets, bit c for cell c (row y = bits 32y … 32y+31):
   * {@code occupied} for OCCUPIED, {@code solid} for OCCUPIED or AT_THRESHOLD (so "free" is a
   * clear solid bit). 256 bytes per patch: a scan's worth of them stays in the L1 cache while
   * the hill climber scores the same neighbourhood a hundred times.
   */
  final long[] occupied;
  final long[] solid;
  private boolean frozen;

  private static final int WORDS = CELLS / 64;

  Patch(long id) {
    this(id, new int[CELLS], new int[CELLS], new float[2 * CELLS], new long[WORDS],
        new long[WORDS]);
  }

  private Patch(
      long id, int[] visits, int[] hits, float[] mean, long[] occupied, long[] solid) {
    this.id = id;
    this.visits = visits;
    this.hits = hits;
    this.mean = mean;
    this.occupied = occupied;
    this.solid = solid;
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
    Patch p = new Patch(id, visits, hits, mean, new long[WORDS], new long[WORDS]);
    for (int c = 0; c < CELLS; c++) {
      p.setState(c, stateOf(hits[c], visits[c]));
    }
    p.frozen = true;
    return p;
  }

  /**
   * The matcher's state of a cell. "Occupancy above 10%" is tested as 10·hits > visits: exact
   * integer arithmetic, where the reference compares the double n/visits with 0.1.
   */
  static byte stateOf(int hits, int visits) {
    if (visits == 0) {
      return FREE;
    }
    long tenHits = 10L * hits;
    return tenHits > visits ? OCCUPIED : tenHits < visits ? FREE : AT_THRESHOLD;
  }

  Patch copy(long newId) {
    return new Patch(
        newId, visits.clone(), hits.clone(), mean.clone(), occupied.clone(), solid.clone());
  }

  /** Cell index within the patch of global cell (i, j). */
  public static int cellIndex(int i, int j) {
    return (i & MASK) | ((j & MASK) << BITS);
  }

  void addVisit(int c) {
    int v = ++visits[c];
    if (isSolid(c)) { // a visit without a hit never raises the occupancy
      setState(c, stateOf(hits[c], v));
    }
  }

  /** A beam ended in cell c at offset (dx, dy) from the cell's centre. */
  void addHit(int c, float dx, float dy) {
    int v = ++visits[c];
    int n = ++hits[c];
    mean[2 * c] += (dx - mean[2 * c]) / n;
    mean[2 * c + 1] += (dy - mean[2 * c + 1]) / n;
    setState(c, stateOf(n, v));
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

  public byte state(int c) {
    return isOccupied(c) ? OCCUPIED : isSolid(c) ? AT_THRESHOLD : FREE;
  }

  boolean isOccupied(int c) {
    return (occupied[c >> 6] & (1L << c)) != 0;
  }

  boolean isSolid(int c) {
    return (solid[c >> 6] & (1L << c)) != 0;
  }

  /** The occupied bits of row y (cells y·32 … y·32+31) in the low 32 bits. */
  long occupiedRow(int y) {
    return occupied[y >> 1] >>> ((y & 1) << 5);
  }

  private void setState(int c, byte s) {
    long bit = 1L << c;
    int w = c >> 6;
    occupied[w] = s == OCCUPIED ? occupied[w] | bit : occupied[w] & ~bit;
    solid[w] = s != FREE ? solid[w] | bit : solid[w] & ~bit;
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
