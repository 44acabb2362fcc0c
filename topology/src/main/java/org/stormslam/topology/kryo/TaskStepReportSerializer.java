package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import java.util.ArrayList;
import java.util.List;
import org.stormslam.core.filter.ParticleValue;
import org.stormslam.topology.messages.TaskStepReport;

public final class TaskStepReportSerializer extends Serializer<TaskStepReport> {

  public TaskStepReportSerializer() {
    setImmutable(true);
  }

  @Override
  public void write(Kryo kryo, Output out, TaskStepReport m) {
    Limits.writeSession(out, m.session());
    out.writeVarLong(m.step(), true);
    out.writeVarInt(m.taskId(), true);
    Limits.writeLength(out, m.values().size());
    List<long[]> ids = m.patchIds();
    for (int k = 0; k < ids.size(); k++) {
      kryo.writeObject(out, m.values().get(k));
      Limits.writeIds(out, ids.get(k));
    }
    out.writeVarLong(m.scoreEvaluations(), true);
    out.writeDouble(m.scanMatchMs());
    out.writeDouble(m.mapUpdateMs());
    out.writeDouble(m.computeMs());
    out.writeDouble(m.gcMs());
  }

  @Override
  public TaskStepReport read(Kryo kryo, Input in, Class<? extends TaskStepReport> type) {
    String session = Limits.readSession(in);
    long step = in.readVarLong(true);
    int taskId = in.readVarInt(true);
    int n = Limits.readLength(in, Limits.MAX_ELEMENTS, "particle values");
    List<ParticleValue> values = new ArrayList<>(Math.min(n, 1024));
    List<long[]> ids = new ArrayList<>(Math.min(n, 1024));
    for (int k = 0; k < n; k++) {
      values.add(kryo.readObject(in, ParticleValue.class));
      ids.add(Limits.readIds(in, "patch ids"));
    }
    long evaluations = in.readVarLong(true);
    double scanMatchMs = in.readDouble();
    double mapUpdateMs = in.readDouble();
    double computeMs = in.readDouble();
    double gcMs = in.readDouble();
    return Limits.validated("task step report", () -> new TaskStepReport(session, step, taskId,
        values, ids, evaluations, scanMatchMs, mapUpdateMs, computeMs, gcMs));
  }
}
