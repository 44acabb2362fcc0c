package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.topology.messages.BestPathMessage;

public final class BestPathMessageSerializer extends Serializer<BestPathMessage> {

  public BestPathMessageSerializer() {
    setImmutable(true);
  }

  @Override
  public void write(Kryo kryo, Output out, BestPathMessage m) {
    Limits.writeSession(out, m.session());
    out.writeVarLong(m.step(), true);
    out.writeVarInt(m.keep(), true);
    int[] indices = m.readingIndices();
    Limits.writeLength(out, indices.length);
    out.writeInts(indices, 0, indices.length, true);
    out.writeDoubles(m.stamps(), 0, indices.length);
    for (Pose2D p : m.poses()) {
      kryo.writeObject(out, p);
    }
  }

  @Override
  public BestPathMessage read(Kryo kryo, Input in, Class<? extends BestPathMessage> type) {
    String session = Limits.readSession(in);
    long step = in.readVarLong(true);
    int keep = in.readVarInt(true);
    int n = Limits.readLength(in, Limits.MAX_ELEMENTS, "best path");
    int[] indices = in.readInts(n, true);
    double[] stamps = in.readDoubles(n);
    Pose2D[] poses = new Pose2D[n];
    for (int k = 0; k < n; k++) {
      poses[k] = kryo.readObject(in, Pose2D.class);
    }
    return Limits.validated("best path",
        () -> new BestPathMessage(session, step, keep, indices, stamps, poses));
  }
}
