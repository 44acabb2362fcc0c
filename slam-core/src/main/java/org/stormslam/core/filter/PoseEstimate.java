package org.stormslam.core.filter;

import java.util.List;
import org.ejml.data.DMatrixRMaj;
import org.ejml.dense.row.CommonOps_DDRM;
import org.ejml.dense.row.factory.DecompositionFactory_DDRM;
import org.ejml.interfaces.decomposition.EigenDecomposition_F64;
import org.stormslam.core.geometry.Pose2D;

/**
 * The particle cloud summarised for a robot: the weighted mean pose (circular mean for the
 * heading), the weighted 3×3 covariance (x, y, theta; row-major), and the principal axes of the
 * x-y block for drawing the uncertainty ellipse (standard deviations along them, and the angle
 * of the major axis).
 */
public record PoseEstimate(
    Pose2D mean, double[] covariance, double majorSigma, double minorSigma, double majorAngle) {

  /** From particle poses and their normalised weights (same order, weights summing to 1). */
  public static PoseEstimate of(List<Pose2D> poses, double[] weights) {
    double mx = 0;
    double my = 0;
    double sc = 0;
    double ss = 0;
    for (int i = 0; i < poses.size(); i++) {
      Pose2D p = poses.get(i);
      mx += weights[i] * p.x();
      my += weights[i] * p.y();
      sc += weights[i] * Math.cos(p.theta());
      ss += weights[i] * Math.sin(p.theta());
    }
    double mt = Math.atan2(ss, sc);
    DMatrixRMaj cov = new DMatrixRMaj(3, 3);
    DMatrixRMaj d = new DMatrixRMaj(3, 1);
    for (int i = 0; i < poses.size(); i++) {
      Pose2D p = poses.get(i);
      d.set(0, 0, p.x() - mx);
      d.set(1, 0, p.y() - my);
      d.set(2, 0, Pose2D.normalizeAngle(p.theta() - mt));
      CommonOps_DDRM.multAddTransB(weights[i], d, d, cov);
    }
    DMatrixRMaj xy = CommonOps_DDRM.extract(cov, 0, 2, 0, 2);
    EigenDecomposition_F64<DMatrixRMaj> eig = DecompositionFactory_DDRM.eig(2, true, true);
    double major = 0;
    double minor = 0;
    double angle = 0;
    if (eig.decompose(xy)) {
      double l0 = eig.getEigenvalue(0).getReal();
      double l1 = eig.getEigenvalue(1).getReal();
      int big = l0 >= l1 ? 0 : 1;
      DMatrixRMaj v = eig.getEigenVector(big);
      major = Math.sqrt(Math.max(0, Math.max(l0, l1)));
      minor = Math.sqrt(Math.max(0, Math.min(l0, l1)));
      angle = v == null ? 0 : Math.atan2(v.get(1, 0), v.get(0, 0));
    }
    return new PoseEstimate(new Pose2D(mx, my, mt), cov.getData().clone(), major, minor, angle);
  }
}
