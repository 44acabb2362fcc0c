package org.stormslam.core.filter;

import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.motion.MotionModel;
import org.stormslam.core.sensor.LaserReading;

/**
 * Decides which readings the filter processes: the first one, then any after the odometry has
 * travelled linearUpdate metres (path length) or turned angularUpdate radians (sum of wrapped
 * turns) since the last processed reading, or, when temporalUpdate ≥ 0, more than that many
 * seconds later. Sees every reading, in order (in the topology: the DispatcherBolt).
 *
 * <p>It also accumulates the motion noise for the next processed reading. The reference draws
 * motion noise at every reading; the particles here move once per processed reading, so the
 * gate adds up the variances that the reference's per-reading draws would have had (σ of each
 * reading-to-reading motion, from the motion model, squared and summed) and the particles draw
 * once with that spread. Drawing once from the whole motion instead (σ linear in a metre of
 * travel rather than in √K small steps) spreads the particles several times wider; on ACES with
 * the ROS defaults that failed loop closures on some seeds.
 */
public final class UpdateGate {

  private final double linearUpdate;
  private final double angularUpdate;
  private final double temporalUpdate;
  private Pose2D lastOdometry;
  private double lastProcessedStamp;
  private double linear;
  private double angular;
  private boolean started;
  private final MotionModel motion;
  private double varX;
  private double varY;
  private double varTheta;
  private Pose2D noise = Pose2D.ZERO;

  public UpdateGate(SlamConfig config) {
    this.motion = new MotionModel(config);
    this.linearUpdate = config.linearUpdate();
    this.angularUpdate = config.angularUpdate();
    this.temporalUpdate = config.temporalUpdate();
  }

  /**
   * What a gate has seen, all of it: with the configuration it was made with, enough to go on
   * exactly where it was (a checkpoint kept outside the process).
   */
  public record State(Pose2D lastOdometry, double lastProcessedStamp, double linear,
      double angular, boolean started, double varX, double varY, double varTheta,
      Pose2D noise) {}

  public State state() {
    return new State(lastOdometry, lastProcessedStamp, linear, angular, started, varX, varY,
        varTheta, noise);
  }

  /** A gate of {@code config} in state {@code s}. */
  public static UpdateGate restore(SlamConfig config, State s) {
    UpdateGate g = new UpdateGate(config);
    g.set(s);
    return g;
  }

  /** A gate in this one's state that goes on independently (a checkpoint of the gate). */
  public UpdateGate copy() {
    UpdateGate c = new UpdateGate(motion, linearUpdate, angularUpdate, temporalUpdate);
    c.set(state());
    return c;
  }

  private void set(State s) {
    lastOdometry = s.lastOdometry();
    lastProcessedStamp = s.lastProcessedStamp();
    linear = s.linear();
    angular = s.angular();
    started = s.started();
    varX = s.varX();
    varY = s.varY();
    varTheta = s.varTheta();
    noise = s.noise();
  }

  private UpdateGate(MotionModel motion, double linearUpdate, double angularUpdate,
      double temporalUpdate) {
    this.motion = motion;
    this.linearUpdate = linearUpdate;
    this.angularUpdate = angularUpdate;
    this.temporalUpdate = temporalUpdate;
  }

  /** Whether {@code reading} is to be processed; call once per reading, in order. */
  public boolean accept(LaserReading reading) {
    Pose2D odom = reading.odometry();
    if (!started) {
      started = true;
      lastOdometry = odom;
      lastProcessedStamp = reading.stamp();
      return true;
    }
    double dx = odom.x() - lastOdometry.x();
    double dy = odom.y() - lastOdometry.y();
    linear += Math.sqrt(dx * dx + dy * dy);
    angular += Math.abs(Pose2D.normalizeAngle(odom.theta() - lastOdometry.theta()));
    Pose2D sigma = motion.noiseSigmas(odom.ominus(lastOdometry));
    varX += sigma.x() * sigma.x();
    varY += sigma.y() * sigma.y();
    varTheta += sigma.theta() * sigma.theta();
    lastOdometry = odom;
    boolean due =
        linear >= linearUpdate
            || angular >= angularUpdate
            || (temporalUpdate >= 0 && reading.stamp() - lastProcessedStamp > temporalUpdate);
    if (due) {
      linear = 0;
      angular = 0;
      lastProcessedStamp = reading.stamp();
      noise = new Pose2D(Math.sqrt(varX), Math.sqrt(varY), Math.sqrt(varTheta));
      varX = 0;
      varY = 0;
      varTheta = 0;
    }
    return due;
  }

  /**
   * Standard deviations (x, y, theta) of the motion noise for the reading last accepted: the
   * root of the summed per-reading variances since the processed reading before it; zero for
   * the first reading.
   */
  public Pose2D motionNoise() {
    return noise;
  }
}
