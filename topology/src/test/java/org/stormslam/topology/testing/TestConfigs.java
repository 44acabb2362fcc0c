package org.stormslam.topology.testing;

import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;

/** Configurations the distributed ≡ serial tests share. */
public final class TestConfigs {

  private TestConfigs() {}

  /** The ACES excerpt, processed often enough to resample several times. */
  public static SlamConfig acesExcerpt() {
    return SlamConfig.defaults()
        .with(Parameter.particles, 20)
        .with(Parameter.linearUpdate, 0.2)
        .with(Parameter.angularUpdate, 0.2)
        .with(Parameter.resampleThreshold, 0.6)
        .with(Parameter.seed, 7);
  }
}
