package org.stormslam.topology.idle;

import java.util.Map;
import java.util.concurrent.TimeUnit;
import java.util.concurrent.locks.LockSupport;
import org.apache.storm.Config;
import org.apache.storm.policy.IWaitStrategy;
import org.apache.storm.utils.ObjectReader;

/**
 * An idle bolt's or spout's wait. A thread with a {@link Doorbell} parks on it: rung, it polls
 * in short parks for {@link #RUNG_PARKS} (the tuple that rang it is queued, or about to be),
 * then parks on its bell again. A thread without one waits as Storm's progressive wait does: a
 * few spins, short parks ({@code topology.bolt.wait.progressive.level1/2.count}), then 1 ms
 * sleeps.
 *
 * <p>Why: a step leaves every bolt but the ScanMatchers idle for the whole scan match, and on a
 * small machine their wake-ups preempt the ScanMatchers (measured with Storm's wait at p = 2 on
 * two cores: 1 000–2 000 context switches a second per idle bolt, ~3 000 preemptions a second
 * per ScanMatcher).
 */
public final class DoorbellWait implements IWaitStrategy {

  /** Short parks (~50 µs each) after a ring: the emitter queues the tuple right after. */
  static final int RUNG_PARKS = 20;
  /** The third level of Storm's progressive wait: its default 1 ms sleep. */
  private static final long THIRD_LEVEL_SLEEP = TimeUnit.MILLISECONDS.toNanos(1);

  private int spins;
  private int shortParks;

  @Override
  public void prepare(Map<String, Object> conf, WaitSituation situation) {
    boolean spout = situation == WaitSituation.SPOUT_WAIT;
    spins = ObjectReader.getInt(conf.get(spout ? Config.TOPOLOGY_SPOUT_WAIT_PROGRESSIVE_LEVEL1_COUNT
        : Config.TOPOLOGY_BOLT_WAIT_PROGRESSIVE_LEVEL1_COUNT));
    shortParks = ObjectReader.getInt(conf.get(spout
        ? Config.TOPOLOGY_SPOUT_WAIT_PROGRESSIVE_LEVEL2_COUNT
        : Config.TOPOLOGY_BOLT_WAIT_PROGRESSIVE_LEVEL2_COUNT));
  }

  @Override
  public int idle(int idleCounter) {
    Doorbell own = Doorbell.own();
    if (own != null) {
      if (idleCounter > 0 && idleCounter <= RUNG_PARKS) {
        LockSupport.parkNanos(1);
        return idleCounter + 1;
      }
      return own.await() ? 1 : RUNG_PARKS + 1;
    }
    if (idleCounter < spins) {
      return idleCounter + 1;
    }
    LockSupport.parkNanos(idleCounter < spins + shortParks ? 1 : THIRD_LEVEL_SLEEP);
    return idleCounter + 1;
  }
}
