package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.topology.messages.StepOutcome;

public final class StepOutcomeSerializer extends Serializer<StepOutcome> {

  public StepOutcomeSerializer() {
    setImmutable(true);
  }

  @Override
  public void write(Kryo kryo, Output out, StepOutcome m) {
    Limits.writeSession(out, m.session());
    out.writeVarLong(m.step(), true);
    kryo.writeObject(out, m.bestPose());
    out.writeDoubles(m.covariance(), 0, 9);
    Limits.writeTimings(out, m.timings());
    int[] live = m.liveTasks();
    Limits.writeLength(out, live.length);
    out.writeInts(live, 0, live.length, true);
  }

  @Override
  public StepOutcome read(Kryo kryo, Input in, Class<? extends StepOutcome> type) {
    String session = Limits.readSession(in);
    long step = in.readVarLong(true);
    Pose2D pose = kryo.readObject(in, Pose2D.class);
    double[] covariance = in.readDoubles(9);
    var timings = Limits.readTimings(in);
    int[] live = in.readInts(Limits.readLength(in, Limits.MAX_ELEMENTS, "live tasks"), true);
    return Limits.validated("step outcome",
        () -> new StepOutcome(session, step, pose, covariance, timings, live));
  }
}
