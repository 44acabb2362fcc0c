# stormslam: every filter parameter at its default — slam_gmapping's, but for the ones named below.
# Copy this file and edit it; a key that is unknown or has no effect is an error.
# seed, maxScoreEvaluations, improvedProposal, correlative*, matchedTurnUpdate, frozenUpdate, calibrateOdometryScale, blendDeadReckoning, matchBetweenSigma and odometryTimeOffset are stormslam's own (not in slam_gmapping);
# resampleThreshold is 0.7 here, 0.5 in slam_gmapping (see the README, "Where we differ").

particles:           30     # number of particles
seed:                42     # seed of the counter-based random streams
delta:               0.05   # map resolution (m per cell)
xmin:                -100   # initial map extent, lower x (m)
ymin:                -100   # initial map extent, lower y (m)
xmax:                100    # initial map extent, upper x (m)
ymax:                100    # initial map extent, upper y (m)
maxMapExtent:        2000   # a reading whose odometry lies outside this square (m), centred on the initial extent, is refused
maxRange:            null   # beams longer than this are not used at all (m); null = laser rangeMax - 0.01
maxUrange:           null   # usable range: beams are matched and traced up to this (m); null = as maxRange
sigma:               0.05   # scan-matcher endpoint sigma (used as a variance divisor)
kernelSize:          1      # half-width of the correspondence search window (cells)
lstep:               0.05   # initial translational step of the hill climber (m)
astep:               0.05   # initial angular step of the hill climber (rad)
iterations:          5      # refinements of the hill climber (step halvings)
maxScoreEvaluations: 0      # the paper's cut-off on score() calls per particle and reading; 0 = off
lsigma:              0.075  # likelihood sigma (used as a variance divisor)
ogain:               3.0    # gain to smooth the likelihood when normalising weights
lskip:               0      # use every (lskip+1)-th beam for matching and weighting
minimumScore:        0      # below this score the particle keeps its odometry guess
improvedProposal:    1      # 1: sample around the scan-matched pose (Grisetti et al. 2007); 0: the reference's proposal
llsamplerange:       0.01   # improved proposal: offset in x and y of the points sampled around the match (m)
lasamplerange:       0.005  # improved proposal: angular offset of the points sampled around the match (rad)
correlativeScore:    0.5    # correlative window search when the climbed match scores below this fraction of the beams; 0 = off (the reference)
correlativeLinearWindow: 0.2  # correlative search: half-width of the window in x and y (m)
correlativeAngularWindow: 0.8 # correlative search: half-width of the window in theta (rad)
correlativeAlongTravel: 1     # 1: a match still poor after the window search searches windows along the odometry's line of travel, back as far as it says it went ahead; stormslam's own
srr:                 0.1    # odometry error in translation as a function of translation
srt:                 0.2    # odometry error in rotation as a function of translation
str:                 0.1    # odometry error in translation as a function of rotation
stt:                 0.2    # odometry error in rotation as a function of rotation
linearUpdate:        1.0    # process a reading after this much travel (m)
angularUpdate:       0.5    # process a reading after this much rotation (rad)
matchedTurnUpdate:   1      # 1: after a turn whose best match turned 1.5-2 times as far as the odometry said, count its rotation that many times (wheels that slip in turns); 0: as reported; stormslam's own
temporalUpdate:      -1     # process a reading after this many seconds; negative = off
frozenUpdate:        0.3    # process a reading when the odometry stood still this long (and 3 readings) while a quarter of the beams moved > 3 cells; 0 = off; stormslam's own
calibrateOdometryScale: 1   # 1: poses between processed readings dead-reckoned with the odometry's translation scale as the best path measured it; 0: as reported; stormslam's own
blendDeadReckoning:  1      # 1: poses between two processed readings dead-reckoned from both (the mismatch at the second spread along the way); 0: from the first only; stormslam's own
matchBetweenSigma:   0.03   # poses between processed readings also matched on the published map, averaged with the dead reckoning (the match taken as this many m off); 0 = off; stormslam's own
odometryTimeOffset:  0      # the odometry given with a scan was measured this many seconds after it (negative: before); stormslam's own
resampleThreshold:   0.7    # resample when Neff < resampleThreshold * particles (ROS: 0.5)
occ_thresh:          0.25   # published map: occupied when hits/visits exceeds this
map_update_interval: 5.0    # seconds of log time between published maps
