package org.stormslam.topology.step;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import com.esotericsoftware.kryo.Kryo;
import java.util.List;
import org.junit.jupiter.api.Test;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.OdometryPairing;
import org.stormslam.core.filter.UpdateGate;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.input.CarmenLogReader;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.TestData;
import org.stormslam.topology.kryo.SlamKryo;

class DispatchSnapshotTest {

  @Test
  void aSnapshotReadBackPairsAndGatesTheRestOfTheLogAsTheOneWritten() throws Exception {
    // taken in the middle of an odometry freeze, with the odometry paired 0.2 s back: the
    // gate's stillness and the pairing's track must come back as they were
    SlamConfig config = SlamConfig.defaults().with(Parameter.odometryTimeOffset, 0.2);
    List<LaserReading> log = CarmenLogReader.read(
        TestData.repoRoot().resolve("testdata/degraded/aces_300_dropout2.clf"));
    OdometryPairing pairing = new OdometryPairing(config);
    UpdateGate gate = new UpdateGate(config);
    int k = 0;
    while (k < 60 || gate.state().stillRepeats() < 5) { // past the standing start
      gate.accept(pairing.pair(log.get(k++)));
    }
    Kryo kryo = SlamKryo.create();
    Pose2D p = new Pose2D(1, 2, 0.3);
    DispatchSnapshot written = new DispatchSnapshot(pairing, gate, k, 9, p, p, p,
        new double[9], 8, 40, log.get(0).laser());
    DispatchSnapshot read = DispatchSnapshot.decode(kryo, written.encode(kryo), config);
    assertEquals(k, read.nextReadingIndex());
    assertSameState(written.gate().state(), read.gate().state());
    assertEquals(written.pairing().state(), read.pairing().state());
    int accepted = 0;
    for (int j = k; j < log.size(); j++) {
      LaserReading a = written.pairing().pair(log.get(j));
      LaserReading b = read.pairing().pair(log.get(j));
      assertEquals(a.odometry(), b.odometry(), "paired odometry of reading " + j);
      boolean due = written.gate().accept(a);
      assertEquals(due, read.gate().accept(b), "gate at reading " + j);
      assertEquals(written.gate().motionNoise(), read.gate().motionNoise(), "noise at " + j);
      accepted += due ? 1 : 0;
    }
    assertTrue(accepted > 5, "the rest of the log is gated: " + accepted + " processed");
  }

  private static void assertSameState(UpdateGate.State a, UpdateGate.State b) {
    assertArrayEquals(a.stillRanges(), b.stillRanges(), "the scan of the stillness");
    UpdateGate.State withoutScan = new UpdateGate.State(a.lastOdometry(), a.lastProcessedStamp(),
        a.linear(), a.angular(), a.started(), a.varX(), a.varY(), a.varTheta(), a.noise(),
        a.stillSince(), b.stillRanges(), a.stillRepeats(), a.turnGain(), a.processedHeading(),
        a.reportedTurn(), a.bestHeading());
    assertEquals(withoutScan, b);
  }
}
