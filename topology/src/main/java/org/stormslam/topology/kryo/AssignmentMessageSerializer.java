package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import java.util.ArrayList;
import java.util.List;
import org.stormslam.topology.messages.AssignmentMessage;

public final class AssignmentMessageSerializer extends Serializer<AssignmentMessage> {

  public AssignmentMessageSerializer() {
    setImmutable(true);
  }

  @Override
  public void write(Kryo kryo, Output out, AssignmentMessage m) {
    Limits.writeSession(out, m.session());
    out.writeVarLong(m.step(), true);
    int[] tasks = m.taskOfParticle();
    Limits.writeLength(out, tasks.length);
    out.writeInts(tasks, 0, tasks.length, true);
    out.writeInts(m.parentOfParticle(), 0, tasks.length, true);
    for (int j = 0; j < tasks.length; j++) {
      Limits.writeIds(out, m.missingPatches(j));
    }
  }

  @Override
  public AssignmentMessage read(Kryo kryo, Input in, Class<? extends AssignmentMessage> type) {
    String session = Limits.readSession(in);
    long step = in.readVarLong(true);
    int n = Limits.readLength(in, Limits.MAX_ELEMENTS, "assignment");
    int[] tasks = in.readInts(n, true);
    int[] parents = in.readInts(n, true);
    List<long[]> missing = new ArrayList<>(Math.min(n, 1024));
    for (int j = 0; j < n; j++) {
      missing.add(Limits.readIds(in, "missing patches"));
    }
    return Limits.validated("assignment message",
        () -> new AssignmentMessage(session, step, tasks, parents, missing));
  }
}
