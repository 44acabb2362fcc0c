package org.stormslam.core.filter;

import java.util.ArrayList;
import java.util.Arrays;
import java.util.List;
import java.util.Optional;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;

/** Turns a particle's trajectory tree path into a pose for every input reading. */
public final class Trajectories {

  /**
   * Odometry travel (m) between the path's processed readings below which its scale is not
   * estimated: over the first metres a centimetre of matching noise is a percent of scale.
   */
  static final double MIN_CALIBRATION_TRAVEL = 5.0;

  /** Reported travel (m) below which an increment's scale is mostly matching noise. */
  static final double MIN_INCREMENT = 0.25;

  /**
   * blendDeadReckoning: metres of travel a radian of turn counts as when a stretch's mismatch is
   * spread along it (a turn in place moves the pose too).
   */
  static final double TURN_AS_TRAVEL = 0.3;

  /**
   * Relocalization: metres of dead-reckoning error a radian of a stretch's rotation mismatch
   * counts as (a heading error of a radian puts a scan's points a metre off at a metre).
   */
  static final double ROTATION_AS_ERROR = 1.0;

  /** Relocalization: below this weight a reading keeps its dead reckoning, unmatched. */
  static final double MIN_MATCH_WEIGHT = 0.01;

  private Trajectories() {}

  /**
   * @param odometry the stamp and odometry of every reading, in input order
   * @param leaf the particle's newest node
   * @param calibrateScale whether the dead reckoning between processed readings scales the
   *     odometry's translation by {@link #odometryScale}
   * @param blend whether the dead reckoning between two processed readings ends at the second:
   *     see {@link #spreadMismatch}
   * @return one pose per reading: the node's pose at processed readings; at a reading k after
   *     processed reading p, {@code pose_p ⊕ (odom_k ⊖ odom_p)}, its translation scaled when a
   *     processed reading follows (the readings after the leaf's keep the odometry as reported:
   *     no match has checked the path there yet, and it is the pose answered for them online,
   *     which the gateway writes for a reading that a trajectory reply does not cover)
   */
  public static List<StampedPose> assemble(
      List<StampedPose> odometry, TrajectoryNode leaf, boolean calibrateScale, boolean blend) {
    return assemble(odometry, leaf, calibrateScale, blend, null, 0);
  }

  /**
   * Matches the scan of a reading between processed ones on the map of the path, from a guess.
   */
  public interface Relocalizer {
    /** The pose the scan of reading {@code readingIndex} matches at, or empty: keep the guess. */
    Optional<Pose2D> match(int readingIndex, Pose2D guess);
  }

  /**
   * {@link #assemble(List, TrajectoryNode, boolean, boolean)}, and then, with a relocalizer, each
   * reading between two processed ones p and q also matched on the map and moved towards the
   * match by the weight a least-squares mean of two estimates gives: the match's error taken as
   * {@code matchSigma} (m); the dead reckoning's as none at p and q (it is tied to both with the
   * blend) and, in between, a bridge that peaks halfway along the travel at the mismatch the dead
   * reckoning from p had at q (its translation plus a radian per metre of its rotation): good
   * odometry keeps its dead reckoning, odometry that lies on this stretch gives way to the map.
   * Readings after the leaf's keep the dead reckoning (the online answer).
   */
  public static List<StampedPose> assemble(List<StampedPose> odometry, TrajectoryNode leaf,
      boolean calibrateScale, boolean blend, Relocalizer relocalizer, double matchSigma) {
    Pose2D[] corrected = new Pose2D[odometry.size()];
    for (TrajectoryNode node = leaf; node != null; node = node.parent()) {
      corrected[node.readingIndex()] = node.pose();
    }
    double scale = calibrateScale ? odometryScale(odometry, leaf) : 1;
    List<StampedPose> out = new ArrayList<>(odometry.size());
    Pose2D anchor = null;
    Pose2D anchorOdometry = null;
    for (int k = 0; k < corrected.length; k++) {
      Pose2D odom = odometry.get(k).pose();
      Pose2D pose;
      if (corrected[k] != null) {
        pose = corrected[k];
        anchor = pose;
        anchorOdometry = odom;
      } else if (anchor != null) {
        pose = reckoned(anchor, odom.ominus(anchorOdometry), k > leaf.readingIndex() ? 1 : scale);
      } else {
        pose = odom;
      }
      out.add(new StampedPose(odometry.get(k).stamp(), pose));
    }
    if (blend) {
      spreadMismatch(out, odometry, corrected, scale);
    }
    if (relocalizer != null) {
      relocalize(out, odometry, corrected, scale, relocalizer, matchSigma);
    }
    return out;
  }

  /** {@code anchor ⊕ d}, the translation of the odometry increment {@code d} scaled. */
  private static Pose2D reckoned(Pose2D anchor, Pose2D d, double scale) {
    return anchor.oplus(new Pose2D(scale * d.x(), scale * d.y(), d.theta()));
  }

  /**
   * Dead reckoning from a processed reading p does not arrive at the next one, q: the odometry
   * drifted, or lies (100 ms ahead, 5% long), and the match at q says by how much. Each reading
   * in between moves by that mismatch (x, y, θ in the map frame) times how far along the stretch
   * it lies — by the odometry's travel, a radian of turn counting {@value #TURN_AS_TRAVEL} m; by
   * reading count where it reports none — so the path runs from match to match. The readings
   * after the last processed one have no q and keep the dead reckoning.
   */
  private static void spreadMismatch(List<StampedPose> out, List<StampedPose> odometry,
      Pose2D[] corrected, double scale) {
    forEachStretch(odometry, corrected, scale, (p, q, e, along) -> {
      for (int k = p + 1; k < q; k++) {
        Pose2D o = out.get(k).pose();
        out.set(k, new StampedPose(out.get(k).stamp(), towards(o, e, along[k - p])));
      }
    });
  }

  /** Two processed readings p and q with readings between them. */
  private interface Stretch {
    /**
     * @param mismatch see {@link #mismatch}
     * @param along see {@link #along}
     */
    void visit(int p, int q, Pose2D mismatch, double[] along);
  }

  /** Visits every stretch between consecutive processed readings, in order. */
  private static void forEachStretch(
      List<StampedPose> odometry, Pose2D[] corrected, double scale, Stretch stretch) {
    int p = -1;
    for (int q = 0; q < corrected.length; q++) {
      if (corrected[q] == null) {
        continue;
      }
      if (p >= 0 && q > p + 1) {
        stretch.visit(p, q, mismatch(odometry, corrected, p, q, scale), along(odometry, p, q));
      }
      p = q;
    }
  }

  /**
   * The mismatch (x, y, θ in the map frame) at processed reading q of the dead reckoning from
   * processed reading p.
   */
  private static Pose2D mismatch(
      List<StampedPose> odometry, Pose2D[] corrected, int p, int q, double scale) {
    Pose2D reckoned =
        reckoned(corrected[p], odometry.get(q).pose().ominus(odometry.get(p).pose()), scale);
    return new Pose2D(corrected[q].x() - reckoned.x(), corrected[q].y() - reckoned.y(),
        Pose2D.normalizeAngle(corrected[q].theta() - reckoned.theta()));
  }

  /**
   * How far along the stretch from p to q each reading lies, from 0 at p to 1 at q: by the
   * odometry's travel, a radian of turn counting {@value #TURN_AS_TRAVEL} m; by reading count
   * where it reports none. Indexed from p.
   */
  private static double[] along(List<StampedPose> odometry, int p, int q) {
    double[] along = new double[q - p + 1];
    for (int k = p + 1; k <= q; k++) {
      Pose2D a = odometry.get(k - 1).pose();
      Pose2D b = odometry.get(k).pose();
      along[k - p] = along[k - p - 1] + Math.hypot(b.x() - a.x(), b.y() - a.y())
          + TURN_AS_TRAVEL * Math.abs(Pose2D.normalizeAngle(b.theta() - a.theta()));
    }
    double total = along[q - p];
    for (int k = p; k <= q; k++) {
      along[k - p] = total > 1e-9 ? along[k - p] / total : (double) (k - p) / (q - p);
    }
    return along;
  }

  /** {@code pose} moved by {@code f} of the difference {@code d} (x, y, θ in the map frame). */
  private static Pose2D towards(Pose2D pose, Pose2D d, double f) {
    return new Pose2D(pose.x() + f * d.x(), pose.y() + f * d.y(),
        Pose2D.normalizeAngle(pose.theta() + f * d.theta()));
  }

  /** See {@link #assemble(List, TrajectoryNode, boolean, boolean, Relocalizer, double)}. */
  private static void relocalize(List<StampedPose> out, List<StampedPose> odometry,
      Pose2D[] corrected, double scale, Relocalizer relocalizer, double matchSigma) {
    double matchVariance = matchSigma * matchSigma;
    forEachStretch(odometry, corrected, scale, (p, q, e, along) -> {
      double m = Math.hypot(e.x(), e.y()) + ROTATION_AS_ERROR * Math.abs(e.theta());
      for (int k = p + 1; k < q; k++) {
        double f = along[k - p];
        double reckonedVariance = 4 * f * (1 - f) * m * m;
        double w = reckonedVariance / (reckonedVariance + matchVariance);
        if (!(w >= MIN_MATCH_WEIGHT)) {
          continue; // the odometry held on this stretch: not worth a match
        }
        Pose2D guess = out.get(k).pose();
        Optional<Pose2D> matched = relocalizer.match(k, guess);
        if (matched.isPresent()) {
          Pose2D d = matched.get();
          out.set(k, new StampedPose(out.get(k).stamp(), towards(guess, new Pose2D(
              d.x() - guess.x(), d.y() - guess.y(),
              Pose2D.normalizeAngle(d.theta() - guess.theta())), w)));
        }
      }
    });
  }

  /**
   * How much farther the path travelled between its processed readings than the odometry said:
   * the median, over the increments between processed readings where the odometry reported at
   * least {@link #MIN_INCREMENT} of travel, of the matched length over the reported one (lengths,
   * so a reversal reported forwards counts as travel too); 1 until those increments add up to
   * {@link #MIN_CALIBRATION_TRAVEL}. The median, not the ratio of the sums: an increment whose
   * odometry froze for part of it (a dropout) is not a scale error, and with 2 s dropouts once a
   * minute the sums put the scale of clean odometry at 1.03. The matcher corrects a wrong scale
   * at every processed reading, but the readings between them are dead-reckoned, and with
   * odometry 5% long that is up to 5 cm per metre: on Intel it raised the error by a quarter.
   */
  static double odometryScale(List<StampedPose> odometry, TrajectoryNode leaf) {
    if (leaf == null) {
      return 1;
    }
    double[] ratios = new double[leaf.depth()];
    int n = 0;
    double reported = 0;
    for (TrajectoryNode node = leaf; node.parent() != null; node = node.parent()) {
      TrajectoryNode before = node.parent();
      Pose2D m = node.pose().ominus(before.pose());
      Pose2D o = odometry.get(node.readingIndex()).pose()
          .ominus(odometry.get(before.readingIndex()).pose());
      double length = Math.hypot(o.x(), o.y());
      if (length >= MIN_INCREMENT) {
        ratios[n++] = Math.hypot(m.x(), m.y()) / length;
        reported += length;
      }
    }
    if (reported < MIN_CALIBRATION_TRAVEL) {
      return 1;
    }
    Arrays.sort(ratios, 0, n);
    return n % 2 == 1 ? ratios[n / 2] : (ratios[n / 2 - 1] + ratios[n / 2]) / 2;
  }
}
