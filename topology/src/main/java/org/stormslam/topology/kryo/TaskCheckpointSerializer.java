package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import java.util.ArrayList;
import java.util.List;
import org.stormslam.topology.messages.MapTransferMessage;
import org.stormslam.topology.messages.ParticleValuesMessage;
import org.stormslam.topology.messages.TaskCheckpoint;

public final class TaskCheckpointSerializer extends Serializer<TaskCheckpoint> {

  public TaskCheckpointSerializer() {
    setImmutable(true);
  }

  @Override
  public void write(Kryo kryo, Output out, TaskCheckpoint c) {
    kryo.writeObject(out, c.values());
    Limits.writeLength(out, c.maps().size());
    for (MapTransferMessage m : c.maps()) {
      kryo.writeObject(out, m);
    }
  }

  @Override
  public TaskCheckpoint read(Kryo kryo, Input in, Class<? extends TaskCheckpoint> type) {
    ParticleValuesMessage values = kryo.readObject(in, ParticleValuesMessage.class);
    int n = Limits.readLength(in, Limits.MAX_ELEMENTS, "maps");
    List<MapTransferMessage> maps = new ArrayList<>();
    for (int k = 0; k < n; k++) {
      maps.add(kryo.readObject(in, MapTransferMessage.class));
    }
    return Limits.validated("task checkpoint", () -> new TaskCheckpoint(values, maps));
  }
}
