# The paper's ACES run: 80 x 80 m map at 5 cm, 100 particles, cut-off of 140 score evaluations.
# Parameters not listed keep their ROS default (see ros-defaults.yaml).

particles: 100               # the paper's largest run (it also reports 20 and 60)
maxScoreEvaluations: 140     # the paper's cut-off on score() calls per particle and reading
delta: 0.05                  # map resolution (m per cell)
xmin: -40                    # 80 x 80 m map centred on the start
ymin: -40
xmax: 40
ymax: 40
linearUpdate: 0.5            # process a reading after 0.5 m of travel
angularUpdate: 0.25          # ... or 0.25 rad of rotation
improvedProposal: 0          # the paper ran the reference's proposal (its timings compare with that)
correlativeScore: 0          # nor a correlative window search: the reference's hill climb alone
resampleThreshold: 0.5       # and the reference's resampling threshold
frozenUpdate: 0              # and the reference's gate: it waits for the odometry to move
matchedTurnUpdate: 0         # and counts turns as the odometry reports them
calibrateOdometryScale: 0    # and the odometry as reported between processed readings
blendDeadReckoning: 0        # from the last processed reading only
matchBetweenSigma: 0         # and not matched on the map
