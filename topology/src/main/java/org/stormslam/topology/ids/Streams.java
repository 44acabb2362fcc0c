package org.stormslam.topology.ids;

/** The topology's stream ids; each carries one message record in a field of the same name. */
public final class Streams {

  /** Spout → ScanMatchers (all) and resampler: a session whose gateway is gone (its id). */
  public static final String ENDS = "ends";
  /** Dispatcher → ScanMatchers (all) and MapBuilding: processed readings (ReadingMessage). */
  public static final String READINGS = "readings";
  /** Dispatcher → MapBuilding: every reading's odometry (OdometryMessage fields). */
  public static final String ODOMETRY = "odometry";
  /** Dispatcher → BestParticleSend: a pose reply per answered scan (PoseReply). */
  public static final String POSES = "poses";
  /** ScanMatcher → resampler: TaskStepReport. */
  public static final String REPORTS = "reports";
  /** ScanMatcher → dispatcher: ReadyMessage. */
  public static final String READY = "ready";
  /** Resampler → dispatcher: StepOutcome. */
  public static final String OUTCOMES = "outcomes";
  /**
   * RewindMessage (a step given up, back to a checkpoint): resampler → dispatcher (a task was
   * lost); dispatcher → every ScanMatcher (before the readings done again); ScanMatcher →
   * resampler (forwarded, ahead of the task's next report).
   */
  public static final String REWINDS = "rewinds";
  /**
   * RejoinMessage: a ScanMatcher or the map builder whose worker was restarted → dispatcher
   * (take me in again at the next checkpoint).
   */
  public static final String REJOINS = "rejoins";
  /** Resampler → MapBuilding: BestPathMessage. */
  public static final String PATHS = "paths";
  /** MapBuilding → MapSend: a MapReply and the TrajectoryReply of the same step. */
  public static final String MAPS = "maps";

  /** The field name of every stream's message. */
  public static final String MESSAGE = "message";

  private Streams() {}
}
