package org.stormslam.core.matching;

import java.util.Arrays;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.map.PatchedGrid;
import org.stormslam.core.sensor.BeamSet;

/**
 * GMapping's scan matcher: a score of how well a reading fits a particle's map at a pose, the
 * hill climber that maximises it (with the paper's cut-off on score evaluations, its
 * Algorithm 2), and the log-likelihood that becomes the particle's weight.
 *
 * <p>Correspondence of one beam: the nearest mean hit point among the occupied cells of the
 * (2·kernelSize+1)² window around the cell of its endpoint.
 *
 * <p>Where we deliberately keep the reference's behaviour: GMapping also asks that the cell one
 * step back towards the sensor (the "free cell", √2 cells back along the beam) be free, but
 * computes that cell as {@code world2map(pfree − phit)} — an offset used as an absolute point —
 * so its test almost always passes. We implemented the test as intended and measured it (ROS
 * defaults, 30 particles): on Intel the translational error rose from 0.049 m to 0.074–0.102 m
 * over four seeds, on ACES it changed nothing beyond seed-to-seed spread. Particle maps hold
 * hits only, so "free" there just means "no hit yet", and the test discards good
 * correspondences on slanted or noise-thickened walls, where hit cells line up along the beam.
 * So there is no free-cell test, which is what the reference effectively does.
 *
 * <p>A beam's correspondence window is looked up in the map once and then remembered while the
 * climber scores the same particle's map on the same reading ({@link Correspondences}): the
 * same result, bit for bit. {@link #score} allocates nothing once that memory fits the reading.
 * An instance holds an evaluation counter and is used by one thread.
 */
public final class ScanMatcher {

  /** GMapping's likelihood of a beam that finds no correspondence. */
  public static final double NULL_LIKELIHOOD = -0.5;

  private static final double NO_MATCH = Correspondences.NONE;

  private final int kernel;
  private final double invSigma;
  private final double invLsigma;
  private final double lstep;
  private final double astep;
  private final int iterations;
  private final int cutoff;
  private final double minimumScore;
  private final Correspondences correspondences;

  private long evaluations;
  /**
   * cos and sin of the last heading scored: four of the climber's six moves keep the heading,
   * so most score() calls reuse them (the bits of the heading, so that −0 is not taken for 0).
   */
  private long cachedThetaBits = Double.doubleToRawLongBits(Double.NaN);
  private double cachedCos = Double.NaN;
  private double cachedSin = Double.NaN;

  public ScanMatcher(SlamConfig config) {
    this.kernel = config.kernelSize();
    this.invSigma = 1.0 / config.sigma();
    this.invLsigma = 1.0 / config.lsigma();
    this.lstep = config.lstep();
    this.astep = config.astep();
    this.iterations = config.iterations();
    this.cutoff = config.maxScoreEvaluations();
    this.minimumScore = config.minimumScore();
    this.correspondences = new Correspondences(kernel);
  }

  /** score() calls made by this matcher so far. */
  public long evaluations() {
    return evaluations;
  }

  /** Σ exp(−μ²/sigma) over the matched beams that find a correspondence. */
  public double score(PatchedGrid grid, BeamSet beams, double x, double y, double theta) {
    return scoreAbove(grid, beams, x, y, theta, Double.NEGATIVE_INFINITY, null);
  }

  /*
   * The score where only a score above {@code floor} matters: the sum stops as soon as the
   * beams left, each adding at most 1 (exp(−t) ≤ 1), cannot lift it above the floor, and the
   * upper bound reached, below the floor, is returned instead. The climber passes its current
   * score and the window search its best: a pose that cannot beat it is never taken, so every
   * choice, the evaluation counts and every output are as with full sums. SLACK covers the
   * rounding of the sums (at most 8192 terms below 1: under 2e-8).
   *
   * The climber visits the beams worst first, as its current pose scores them (#orderBeams):
   * a losing move then runs out of room after a few dozen beams instead of near the last. A
   * score that reaches the end is summed again in beam order, so it is the full sum bit for
   * bit. ACES, one thread, per processed reading: 21.4 ms before, 17.1 with the bound, 11.8
   * with the order too.
   */
  private static final double SLACK = 1e-6;

  /** Per beam, its term in the last score (every one of them if that score was summed out). */
  private double[] terms = new double[0];
  /** The climber's order of the beams, worst first, and the terms of its current pose. */
  private int[] order = new int[0];
  private double[] winnerTerms = new double[0];

  /** The score where only a score above {@code floor} matters, in beam order. */
  double scoreAbove(PatchedGrid grid, BeamSet beams, double x, double y, double theta,
      double floor) {
    return scoreAbove(grid, beams, x, y, theta, floor, null);
  }

  /** The same, visiting the beams in {@code visit} order (null: beam order). */
  private double scoreAbove(PatchedGrid grid, BeamSet beams, double x, double y, double theta,
      double floor, int[] visit) {
    evaluations++;
    long bits = Double.doubleToRawLongBits(theta);
    if (bits != cachedThetaBits) {
      cachedThetaBits = bits;
      cachedCos = Math.cos(theta);
      cachedSin = Math.sin(theta);
    }
    double c = cachedCos;
    double s = cachedSin;
    correspondences.use(grid, beams);
    int n = beams.matchedBeams();
    if (terms.length < n) {
      terms = new double[n];
    }
    double sum = 0;
    double limit = floor - SLACK;
    for (int k = 0; k < n; k++) {
      int b = visit == null ? k : visit[k];
      double mu2 = correspondence(beams, b, x, y, c, s);
      double term = mu2 != NO_MATCH ? expTable(mu2 * invSigma) : 0;
      terms[b] = term;
      sum += term;
      double bound = sum + (n - 1 - k);
      if (bound < limit) {
        return bound;
      }
    }
    if (visit != null) {
      sum = 0;
      for (int b = 0; b < n; b++) {
        sum += terms[b];
      }
    }
    return sum;
  }

  /** Buckets of the beams' order: terms in [k/ORDER_BUCKETS, (k+1)/ORDER_BUCKETS) share one. */
  private static final int ORDER_BUCKETS = 256;
  private final int[] bucketStart = new int[ORDER_BUCKETS + 1];

  /**
   * Orders the beams by {@code scored} (their terms at a pose), smallest first, in buckets (a
   * counting sort; in beam order within a bucket): the beams a neighbouring pose most likely
   * also scores low come first.
   */
  private int[] orderBeams(double[] scored, int n) {
    if (order.length < n) {
      order = new int[n];
    }
    Arrays.fill(bucketStart, 0);
    for (int b = 0; b < n; b++) {
      bucketStart[bucket(scored[b]) + 1]++;
    }
    for (int k = 0; k < ORDER_BUCKETS; k++) {
      bucketStart[k + 1] += bucketStart[k];
    }
    for (int b = 0; b < n; b++) {
      order[bucketStart[bucket(scored[b])]++] = b;
    }
    return order;
  }

  private static int bucket(double term) {
    return Math.min((int) (term * ORDER_BUCKETS), ORDER_BUCKETS - 1);
  }

  /**
   * The particle's log-likelihood of the reading at the pose: Σ −μ²/lsigma over beams with a
   * correspondence, plus NULL_LIKELIHOOD/lsigma for each beam without one.
   */
  public double likelihood(PatchedGrid grid, BeamSet beams, Pose2D pose) {
    double c = Math.cos(pose.theta());
    double s = Math.sin(pose.theta());
    double noHit = NULL_LIKELIHOOD * invLsigma;
    correspondences.use(grid, beams);
    double l = 0;
    for (int b = 0, n = beams.matchedBeams(); b < n; b++) {
      double mu2 = correspondence(beams, b, pose.x(), pose.y(), c, s);
      l += mu2 != NO_MATCH ? -mu2 * invLsigma : noHit;
    }
    return l;
  }

  /*
   * exp(−t) by table and linear interpolation on [0, 8) (the score's t = μ²/sigma stays below
   * 0.4 with the defaults), Math.exp beyond. Absolute error < 5e-7, against a term of up to 1;
   * it made the filter step ~24% faster on ACES. Like Math.exp, it is the same function on
   * every task, so distributed still equals serial bit for bit.
   */
  private static final int EXP_STEPS = 4096;
  private static final double EXP_RANGE = 8;
  private static final double[] EXP = new double[EXP_STEPS + 2];

  static {
    for (int k = 0; k < EXP.length; k++) {
      EXP[k] = Math.exp(-k * EXP_RANGE / EXP_STEPS);
    }
  }

  /** exp(−t) for t ≥ 0. */
  static double expTable(double t) {
    if (t >= EXP_RANGE) {
      return Math.exp(-t);
    }
    double u = t * (EXP_STEPS / EXP_RANGE);
    int k = (int) u;
    double f = u - k;
    return EXP[k] + f * (EXP[k + 1] - EXP[k]);
  }

  /** Squared distance from beam b's endpoint to its best correspondence, or NO_MATCH. */
  private double correspondence(BeamSet beams, int b, double x, double y, double c, double s) {
    double hx = beams.hitX(b);
    double hy = beams.hitY(b);
    double px = x + c * hx - s * hy;
    double py = y + s * hx + c * hy;
    return correspondences.squaredDistance(b, px, py);
  }

  /** The result of matching one particle: its new pose and the score there. */
  public record Match(Pose2D pose, double score, int evaluations) {}

  /**
   * Hill climbing from {@code guess}: try ±lstep in x and y (world frame) and ±astep in theta,
   * move to the best improving neighbour; when none improves, halve both steps, up to
   * {@code iterations} times. With a cut-off, stop after that many score evaluations (the
   * paper's Algorithm 2). Then apply minimumScore: below it, the guess is kept.
   */
  public Match match(PatchedGrid grid, BeamSet beams, Pose2D guess) {
    long start = evaluations;
    double cx = guess.x();
    double cy = guess.y();
    double ct = guess.theta();
    visitedCount = 0;
    double current = scoreOnce(grid, beams, cx, cy, ct, Double.NEGATIVE_INFINITY, null);
    int n = beams.matchedBeams();
    if (winnerTerms.length < n) {
      winnerTerms = new double[n];
    }
    int[] visit = orderBeams(terms, n);
    double best = -1;
    double l = lstep;
    double a = astep;
    int refinements = 0;
    int arrivedBy = -1; // the move that led to the current pose at this step size
    do {
      if (best >= current) {
        refinements++;
        l *= 0.5;
        a *= 0.5;
        arrivedBy = -1;
      }
      best = current;
      double bx = cx;
      double by = cy;
      double bt = ct;
      int chosen = -1;
      for (int move = 0; move < 6 && !cutOff(start); move++) {
        if (move == (arrivedBy ^ 1)) {
          // Undoing the last move returns to the pose we left for a strictly better score:
          // it cannot win, so the reference's re-evaluation of it is skipped.
          continue;
        }
        double x = cx;
        double y = cy;
        double t = ct;
        switch (move) {
          case 0 -> x += l;
          case 1 -> x -= l;
          case 2 -> y -= l;
          case 3 -> y += l;
          case 4 -> t += a;
          default -> t -= a;
        }
        double sc = scoreOnce(grid, beams, x, y, t, current, visit);
        if (sc > current) {
          current = sc;
          bx = x;
          by = y;
          bt = t;
          chosen = move;
          System.arraycopy(terms, 0, winnerTerms, 0, n); // summed out: it beat the floor
        }
      }
      cx = bx;
      cy = by;
      ct = bt;
      arrivedBy = chosen;
      if (chosen >= 0) {
        visit = orderBeams(winnerTerms, n);
      }
    } while ((current > best || refinements < iterations) && !cutOff(start));
    int used = (int) (evaluations - start);
    if (!(current > minimumScore)) {
      return new Match(guess, current, used);
    }
    return new Match(new Pose2D(cx, cy, Pose2D.normalizeAngle(ct)), current, used);
  }

  /*
   * The poses this match has scored, as raw bits, with their scores. After a halving the climber
   * often steps onto a pose it scored at the larger step (x + l/2 + l/2 lands on x + l, bit for
   * bit, more often than not): about 5% of its calls on ACES and Simbad. Such a call returns the
   * remembered score and still counts as an evaluation, so the cut-off and the evaluation counts
   * are the reference's and every output stays the same. A pose that could not beat the score of
   * its time is remembered with the bound it stopped at: the current score only rises, so it
   * cannot beat a later one either.
   */
  private static final int VISITED = 64;
  private final long[] visitedPoses = new long[3 * VISITED];
  private final double[] visitedScores = new double[VISITED];
  private int visitedCount;

  private double scoreOnce(PatchedGrid grid, BeamSet beams, double x, double y, double t,
      double floor, int[] visit) {
    long bx = Double.doubleToRawLongBits(x);
    long by = Double.doubleToRawLongBits(y);
    long bt = Double.doubleToRawLongBits(t);
    for (int k = 0; k < visitedCount; k++) {
      if (visitedPoses[3 * k] == bx && visitedPoses[3 * k + 1] == by
          && visitedPoses[3 * k + 2] == bt) {
        evaluations++;
        return visitedScores[k];
      }
    }
    double sc = scoreAbove(grid, beams, x, y, t, floor, visit);
    if (visitedCount < VISITED) {
      visitedPoses[3 * visitedCount] = bx;
      visitedPoses[3 * visitedCount + 1] = by;
      visitedPoses[3 * visitedCount + 2] = bt;
      visitedScores[visitedCount++] = sc;
    }
    return sc;
  }

  private boolean cutOff(long start) {
    return cutoff > 0 && evaluations - start >= cutoff;
  }
}
