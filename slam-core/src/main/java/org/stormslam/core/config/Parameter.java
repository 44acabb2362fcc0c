package org.stormslam.core.config;

/**
 * Every tunable of the filter, under the name ROS {@code slam_gmapping} users know, with its
 * default and valid range. This enum is the single list: the YAML loader, the command-line
 * flags and the README's parameter table all come from it.
 *
 * <p>{@code maxRange} and {@code maxUrange} default to NaN, meaning "the laser's rangeMax minus
 * 1 cm", as the ROS node does.
 */
public enum Parameter {
  particles("number of particles", 30, 1, 100_000, true),
  seed("seed of the counter-based random streams", 42, 0, Long.MAX_VALUE, true),
  delta("map resolution (m per cell)", 0.05, 0.001, 10, false),
  xmin("initial map extent, lower x (m)", -100, -1e6, 1e6, false),
  ymin("initial map extent, lower y (m)", -100, -1e6, 1e6, false),
  xmax("initial map extent, upper x (m)", 100, -1e6, 1e6, false),
  ymax("initial map extent, upper y (m)", 100, -1e6, 1e6, false),
  maxMapExtent("side of the square, centred on the initial extent, that a reading's odometry"
      + " must lie in (m): it bounds every particle's map; a reading outside is refused", 2000,
      1, 1e6, false),
  maxRange("beams longer than this are not used at all (m); default: laser rangeMax − 0.01",
      Double.NaN, 0, 1e4, false),
  maxUrange("usable range: beams are matched and traced up to this (m); default: maxRange",
      Double.NaN, 0, 1e4, false),
  sigma("scan-matcher endpoint sigma (used as a variance divisor)", 0.05, 1e-9, 1e3, false),
  kernelSize("half-width of the correspondence search window (cells)", 1, 0, 10, true),
  lstep("initial translational step of the hill climber (m)", 0.05, 1e-9, 10, false),
  astep("initial angular step of the hill climber (rad)", 0.05, 1e-9, 3.2, false),
  iterations("refinements of the hill climber (step halvings)", 5, 0, 100, true),
  maxScoreEvaluations("the paper's cut-off on score() calls per particle and reading; 0 = off",
      0, 0, 1_000_000, true),
  lsigma("likelihood sigma (used as a variance divisor)", 0.075, 1e-9, 1e3, false),
  ogain("gain to smooth the likelihood when normalising weights", 3.0, 1e-9, 1e6, false),
  lskip("use every (lskip+1)-th beam for matching and weighting", 0, 0, 1000, true),
  minimumScore("below this score the particle keeps its odometry guess", 0, 0, 1e9, false),
  improvedProposal("1: sample around the scan-matched pose (Grisetti et al. 2007); 0: the"
      + " reference's proposal (the match of a motion-model sample)", 1, 0, 1, true),
  llsamplerange("improved proposal: offset in x and y of the points sampled around the match (m)",
      0.01, 0, 1, false),
  lasamplerange("improved proposal: angular offset of the points sampled around the match (rad)",
      0.005, 0, 1, false),
  correlativeScore("search a window around the guess (correlative, coarse to fine) when the"
      + " climbed match scores below this fraction of the matched beams; 0 = off (the reference)",
      0.5, 0, 1, false),
  correlativeLinearWindow("correlative search: half-width of the window in x and y (m)",
      0.2, 0, 5, false),
  correlativeAngularWindow("correlative search: half-width of the window in theta (rad)",
      0.8, 0, 3.2, false),
  correlativeAlongTravel("1: a match still poor after the window search searches windows along"
      + " the odometry's line of travel, as far back as it says the robot went ahead; 0: off",
      1, 0, 1, true),
  srr("odometry error in translation as a function of translation", 0.1, 0, 100, false),
  srt("odometry error in rotation as a function of translation", 0.2, 0, 100, false),
  str("odometry error in translation as a function of rotation", 0.1, 0, 100, false),
  stt("odometry error in rotation as a function of rotation", 0.2, 0, 100, false),
  linearUpdate("process a reading after this much travel (m)", 1.0, 0, 1e6, false),
  angularUpdate("process a reading after this much rotation (rad)", 0.5, 0, 1e6, false),
  matchedTurnUpdate("1: after a reading processed for its rotation whose best match turned 1.5"
      + " to 2 times as far as the odometry said, the gate counts the odometry's rotation that many"
      + " times (wheels that slip in turns); 0: as reported (the reference)", 1, 0, 1, true),
  temporalUpdate("process a reading after this many seconds; negative = off", -1, -1, 1e9, false),
  frozenUpdate("process a reading when the odometry has not changed for this many seconds but"
      + " a quarter of the beams moved by more than three map cells; 0 = off (the reference)",
      0.3, 0, 1e6, false),
  calibrateOdometryScale("1: the poses between processed readings are dead-reckoned with the"
      + " odometry's translation scaled as the best path measured it; 0: as reported (the"
      + " reference)", 1, 0, 1, true),
  blendDeadReckoning("1: the poses between two processed readings are dead-reckoned from both:"
      + " the mismatch at the second spread along the way; 0: from the first only (as the"
      + " reference's odometry between its updates)", 1, 0, 1, true),
  matchBetweenSigma("the poses between processed readings are also matched on the published map"
      + " and averaged with the dead reckoning, the match taken as this many metres off and the dead"
      + " reckoning as the mismatch it had at the next processed reading; 0 = off (dead reckoning"
      + " only, as the reference)", 0.03, 0, 1, false),
  odometryTimeOffset("the odometry given with a scan was measured this many seconds after the"
      + " scan (negative: before); the filter moves it to the scan's time", 0, -1, 1, false),
  resampleThreshold("resample when Neff < resampleThreshold * particles (the reference: 0.5)", 0.7,
      0, 1, false),
  occ_thresh("published map: occupied when hits/visits exceeds this", 0.25, 0, 1, false),
  map_update_interval("seconds of log time between published maps", 5.0, 0, 1e9, false);

  private final String description;
  private final double defaultValue;
  private final double min;
  private final double max;
  private final boolean integral;

  Parameter(String description, double defaultValue, double min, double max, boolean integral) {
    this.description = description;
    this.defaultValue = defaultValue;
    this.min = min;
    this.max = max;
    this.integral = integral;
  }

  public String description() {
    return description;
  }

  public double defaultValue() {
    return defaultValue;
  }

  public double min() {
    return min;
  }

  public double max() {
    return max;
  }

  public boolean integral() {
    return integral;
  }

  /**
   * A value of this parameter as a person writes it: a whole number for an integral parameter
   * (when the value is one), otherwise Java's shortest decimal.
   */
  public String format(double v) {
    return integral && Double.isFinite(v) && v == Math.rint(v) ? Long.toString((long) v)
        : Double.toString(v);
  }

  /** Looks a parameter up by its exact (ROS) name; null when there is none. */
  public static Parameter byName(String name) {
    for (Parameter p : values()) {
      if (p.name().equals(name)) {
        return p;
      }
    }
    return null;
  }
}
