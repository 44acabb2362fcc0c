package org.stormslam.core.filter;

import java.util.Arrays;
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
 *
 * <p>Frozen odometry (stormslam's own, {@code frozenUpdate}): odometry that has not changed at
 * all for {@code frozenUpdate} seconds and {@value #FROZEN_REPEATS} readings while the scans show
 * motion — a quarter of their beams have moved by more than three map cells since the odometry
 * last changed — is taken as lost, not as a robot standing still, and the reading is processed;
 * while it stays frozen, so is one every {@code frozenUpdate} seconds whose scan moved against
 * the last one processed: the scan matcher finds the motion the odometry did not report, a little
 * at a time. The reference (and {@code frozenUpdate: 0}) waits for the odometry to move again,
 * and the motion of a dropout is never matched: two seconds at walking pace are a metre, beyond
 * any search window. Each threshold is one that a weaker version failed on a clean log: a
 * quarter of the beams, not the median, as driving down a corridor moves only the beams ahead and
 * behind; three cells, as ACES's ranges come in 5 cm steps and its robot, standing still for a
 * minute, sees a quarter of them change by one step, and by two as people walk by; three
 * repeated readings, as the Intel log pairs single scans from other moments with a repeated
 * odometry pose, half their beams metres away.
 *
 * <p>Turns the odometry under-reports (stormslam's own, {@code matchedTurnUpdate}): wheels that
 * slip in a turn in place report part of it, and the gate, counting the reported rotation,
 * processes a reading only after {@code angularUpdate} of it — on a log that reports half of each
 * such turn, after twice the rotation: half as many readings a turn, each twice as far from the
 * last. Told each processed reading's best pose ({@link #matched}), the gate compares, for a
 * reading processed for its rotation in one direction (the net reported turn at least
 * {@value #MONOTONE} of the rotation the gate needed), how far the best pose turned since the
 * processed reading before with how far the odometry said; when the match turned
 * {@value #GAIN_FROM} times as far or more, the gate counts the odometry's rotation that many
 * times (at most {@value #GAIN_AT_MOST}) until the next such reading says otherwise; once it
 * counts more, {@value #GAIN_KEPT_FROM} times is enough to go on (a turn of a slipping robot
 * processed twice as often matches 1.3 times now and then, and dropping to the reported rotation
 * there lost seeds the gain had saved). The threshold is above what the clean logs show: ACES's
 * turns match at most 1.33 times the reported rotation (the best particle changes, the matcher
 * corrects a heading) and its gate processes the same readings as without the rule; Intel's
 * reach 1.5–1.75 once or twice a run (seed 1: 1064 processed readings against 1063). "In one
 * direction", because ACES's odometry wobbles: readings processed after 0.5 rad of small turns
 * back and forth, 0.04 rad net, match twice or five times that. The reference (and {@code
 * matchedTurnUpdate: 0}) counts the rotation as reported.
 */
public final class UpdateGate {

  /** Readings that repeat the odometry before it counts as frozen (with frozenUpdate). */
  static final int FROZEN_REPEATS = 3;
  /** matchedTurnUpdate: the match turned this many times as far as the odometry, or more. */
  static final double GAIN_FROM = 1.5;
  /** matchedTurnUpdate: with a gain already, the match turned this many times as far, or more. */
  static final double GAIN_KEPT_FROM = 1.2;
  /** matchedTurnUpdate: the largest gain on the odometry's rotation. */
  static final double GAIN_AT_MOST = 2;
  /** matchedTurnUpdate: the fraction of the rotation the gate needed that must be a net turn. */
  static final double MONOTONE = 0.8;

  private final double linearUpdate;
  private final double angularUpdate;
  private final double temporalUpdate;
  private final SlamConfig config;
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
  // since when the odometry has not changed, and the scan then (both moved on by a reading
  // processed while it stays frozen); the readings since that repeated it
  private double stillSince;
  private float[] stillRanges;
  private int stillRepeats;
  // matchedTurnUpdate: the gain on the reported rotation; the odometry's heading at the last
  // processed reading; the net turn it reported since the one before (NaN: that reading was not
  // processed for a turn in one direction); the best pose's heading at the one before
  private double turnGain = 1;
  private double processedHeading;
  private double reportedTurn = Double.NaN;
  private double bestHeading = Double.NaN;

  public UpdateGate(SlamConfig config) {
    this.config = config;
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
      Pose2D noise, double stillSince, float[] stillRanges, int stillRepeats, double turnGain,
      double processedHeading, double reportedTurn, double bestHeading) {}

  public State state() {
    return new State(lastOdometry, lastProcessedStamp, linear, angular, started, varX, varY,
        varTheta, noise, stillSince, stillRanges, stillRepeats, turnGain, processedHeading,
        reportedTurn, bestHeading);
  }

  /** A gate of {@code config} in state {@code s}. */
  public static UpdateGate restore(SlamConfig config, State s) {
    UpdateGate g = new UpdateGate(config);
    g.set(s);
    return g;
  }

  /** A gate in this one's state that goes on independently (a checkpoint of the gate). */
  public UpdateGate copy() {
    UpdateGate c = new UpdateGate(config, motion);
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
    stillSince = s.stillSince();
    stillRanges = s.stillRanges(); // never written to: a reading's ranges, or null
    stillRepeats = s.stillRepeats();
    turnGain = s.turnGain();
    processedHeading = s.processedHeading();
    reportedTurn = s.reportedTurn();
    bestHeading = s.bestHeading();
  }

  private UpdateGate(SlamConfig config, MotionModel motion) {
    this.config = config;
    this.motion = motion;
    this.linearUpdate = config.linearUpdate();
    this.angularUpdate = config.angularUpdate();
    this.temporalUpdate = config.temporalUpdate();
  }

  /** Whether {@code reading} is to be processed; call once per reading, in order. */
  public boolean accept(LaserReading reading) {
    Pose2D odom = reading.odometry();
    if (!started) {
      started = true;
      lastOdometry = odom;
      lastProcessedStamp = reading.stamp();
      stillSince = reading.stamp();
      stillRanges = reading.ranges();
      processedHeading = odom.theta();
      return true;
    }
    if (odom.equals(lastOdometry)) {
      stillRepeats++;
    } else {
      stillSince = reading.stamp();
      stillRanges = reading.ranges();
      stillRepeats = 0;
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
    boolean turned = angular * turnGain >= angularUpdate;
    boolean due =
        linear >= linearUpdate
            || turned
            || (temporalUpdate >= 0 && reading.stamp() - lastProcessedStamp > temporalUpdate)
            || movedWhileFrozen(reading);
    if (due) {
      double turn = Math.abs(Pose2D.normalizeAngle(odom.theta() - processedHeading));
      reportedTurn = turned && linear < linearUpdate
          && turn >= MONOTONE * angularUpdate / turnGain ? turn : Double.NaN;
      processedHeading = odom.theta();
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
   * The best pose of the reading last accepted, once its step is done: with matchedTurnUpdate,
   * how far it turned since the best pose before sets the gain on the odometry's rotation when
   * that reading was processed for a turn (see the class comment). Call once per processed
   * reading, in order, before the next reading is gated.
   */
  public void matched(Pose2D best) {
    if (config.matchedTurnUpdate() && !Double.isNaN(reportedTurn) && !Double.isNaN(bestHeading)) {
      double ratio = Math.abs(Pose2D.normalizeAngle(best.theta() - bestHeading)) / reportedTurn;
      turnGain = ratio >= GAIN_FROM || (turnGain > 1 && ratio >= GAIN_KEPT_FROM)
          ? Math.min(ratio, GAIN_AT_MOST) : 1;
    }
    bestHeading = best.theta();
  }

  /**
   * Whether {@code reading} comes after {@code frozenUpdate} seconds and FROZEN_REPEATS readings
   * of unchanged odometry (and as long since the last processed reading) with a quarter of its
   * beams moved by more than three map cells against the scan of then; such a reading becomes
   * the new scan of then.
   */
  private boolean movedWhileFrozen(LaserReading reading) {
    double frozenUpdate = config.frozenUpdate();
    if (frozenUpdate <= 0 || reading.stamp() - stillSince < frozenUpdate
        || stillRepeats < FROZEN_REPEATS
        || reading.stamp() - lastProcessedStamp < frozenUpdate
        || stillRanges.length != reading.ranges().length
        || upperQuartileChange(reading, stillRanges) <= 3 * config.delta()) {
      return false;
    }
    stillRanges = reading.ranges();
    stillSince = reading.stamp();
    return true;
  }

  /**
   * The upper quartile of |r − r'| over the beams that are returns within the usable range in
   * both scans; 0 when none are.
   */
  private double upperQuartileChange(LaserReading reading, float[] before) {
    double rangeMin = reading.laser().rangeMin();
    double usable = config.maxUrange(reading.laser().rangeMax());
    float[] now = reading.ranges();
    double[] d = new double[now.length];
    int n = 0;
    for (int i = 0; i < now.length; i++) {
      if (now[i] > rangeMin && now[i] < usable && before[i] > rangeMin && before[i] < usable) {
        d[n++] = Math.abs(now[i] - before[i]);
      }
    }
    if (n == 0) {
      return 0;
    }
    Arrays.sort(d, 0, n);
    return d[3 * n / 4];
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
