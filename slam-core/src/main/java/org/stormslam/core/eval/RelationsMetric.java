package org.stormslam.core.eval;

import java.io.IOException;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.Collections;
import java.util.Comparator;
import java.util.List;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.input.LineInput;

/**
 * Scores a trajectory against a Freiburg relations file ({@code t1 t2 x y z roll pitch yaw} per
 * line; only x, y and yaw are used). Each stamp is matched to the trajectory pose with the
 * nearest stamp, if one lies within the tolerance (relations stamps equal the scan stamps to
 * within 5 µs). The error of a relation is {@code e = (pose(t2) ⊖ pose(t1)) ⊖ relation}, its
 * translational part |(e.x, e.y)| and rotational part |e.θ|.
 */
public final class RelationsMetric {

  /** Default stamp-matching tolerance: 1 ms. */
  public static final double DEFAULT_TOLERANCE = 1e-3;

  private static final int FIELDS = 8;

  private RelationsMetric() {}

  public static RelationsResult evaluate(List<StampedPose> trajectory, Path relationsFile)
      throws IOException {
    return evaluate(trajectory, readRelations(relationsFile), DEFAULT_TOLERANCE);
  }

  public static RelationsResult evaluate(
      List<StampedPose> trajectory, List<Relation> relations, double toleranceSeconds) {
    SampleStats trans = new SampleStats();
    SampleStats rot = new SampleStats();
    SampleStats transSq = new SampleStats();
    SampleStats rotSq = new SampleStats();
    for (RelationError e : errors(trajectory, relations, toleranceSeconds)) {
      double t = e.translation();
      double a = e.rotationDeg();
      trans.add(t);
      rot.add(a);
      transSq.add(t * t);
      rotSq.add(a * a);
    }
    int used = trans.count();
    return new RelationsResult(relations.size(), used, relations.size() - used,
        trans.mean(), trans.std(), rot.mean(), rot.std(),
        transSq.mean(), transSq.std(), rotSq.mean(), rotSq.std());
  }

  /** The error of every relation whose two stamps have a pose, in the file's order. */
  public static List<RelationError> errors(
      List<StampedPose> trajectory, List<Relation> relations, double toleranceSeconds) {
    if (!(toleranceSeconds >= 0)) {
      throw new IllegalArgumentException(
          "stamp tolerance must be a non-negative number of seconds: " + toleranceSeconds);
    }
    StampIndex poses = new StampIndex(trajectory, toleranceSeconds);
    List<RelationError> errors = new ArrayList<>();
    for (Relation r : relations) {
      Pose2D p1 = poses.at(r.t1());
      Pose2D p2 = poses.at(r.t2());
      if (p1 != null && p2 != null) {
        Pose2D e = p2.ominus(p1).ominus(r.motion());
        errors.add(new RelationError(r, p1, p2, Math.hypot(e.x(), e.y()),
            Math.toDegrees(Math.abs(e.theta()))));
      }
    }
    return errors;
  }

  public static List<Relation> readRelations(Path file) throws IOException {
    List<Relation> relations = new ArrayList<>();
    try (LineInput in = LineInput.open(file)) {
      for (String line = in.nextLine(); line != null; line = in.nextLine()) {
        String[] f = LineInput.splitOnBlanks(line);
        if (f.length == 0 || f[0].startsWith("#")) {
          continue;
        }
        in.expectFieldCount(f, FIELDS, "relation (t1 t2 x y z roll pitch yaw)");
        double[] v = new double[FIELDS];
        for (int i = 0; i < FIELDS; i++) {
          v[i] = in.parseDouble(f[i], "field " + (i + 1));
          if (!Double.isFinite(v[i])) {
            throw in.error("field " + (i + 1) + " is not finite: " + f[i]);
          }
        }
        relations.add(new Relation(v[0], v[1], new Pose2D(v[2], v[3], v[7])));
      }
    }
    return Collections.unmodifiableList(relations);
  }

  /** Trajectory poses by stamp, for nearest-stamp look-ups. */
  private static final class StampIndex {
    private final double[] stamps;
    private final Pose2D[] poses;
    private final double tolerance;

    StampIndex(List<StampedPose> trajectory, double tolerance) {
      List<StampedPose> sorted = new ArrayList<>(trajectory);
      sorted.sort(Comparator.comparingDouble(StampedPose::stamp));
      stamps = sorted.stream().mapToDouble(StampedPose::stamp).toArray();
      poses = sorted.stream().map(StampedPose::pose).toArray(Pose2D[]::new);
      this.tolerance = tolerance;
    }

    /** The pose with the stamp nearest to {@code t}, or null if none is within tolerance. */
    Pose2D at(double t) {
      int i = Arrays.binarySearch(stamps, t);
      if (i >= 0) {
        return poses[i];
      }
      int after = -i - 1;
      int best = -1;
      if (after < stamps.length) {
        best = after;
      }
      if (after > 0 && (best < 0 || t - stamps[after - 1] <= stamps[after] - t)) {
        best = after - 1;
      }
      return best >= 0 && Math.abs(stamps[best] - t) <= tolerance ? poses[best] : null;
    }
  }
}
