package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import java.util.ArrayList;
import java.util.List;
import org.stormslam.core.map.PatchedGrid.PlacedPatch;
import org.stormslam.topology.messages.MapTransferMessage;

public final class MapTransferMessageSerializer extends Serializer<MapTransferMessage> {

  public MapTransferMessageSerializer() {
    setImmutable(true);
  }

  @Override
  public void write(Kryo kryo, Output out, MapTransferMessage m) {
    Limits.writeSession(out, m.session());
    out.writeVarLong(m.step(), true);
    out.writeVarInt(m.destinationTask(), true);
    out.writeVarInt(m.particleIndex(), true);
    Limits.writeLength(out, m.patchesNotAlreadyThere().size());
    for (PlacedPatch p : m.patchesNotAlreadyThere()) {
      kryo.writeObject(out, p);
    }
    long[] ids = m.allPatchIds();
    Limits.writeLength(out, ids.length);
    out.writeLongs(ids, 0, ids.length);
  }

  @Override
  public MapTransferMessage read(Kryo kryo, Input in, Class<? extends MapTransferMessage> type) {
    String session = Limits.readSession(in);
    long step = in.readVarLong(true);
    int destination = in.readVarInt(true);
    int particle = in.readVarInt(true);
    int n = Limits.readLength(in, Limits.MAX_ELEMENTS, "transferred patches");
    List<PlacedPatch> patches = new ArrayList<>(Math.min(n, 1024));
    for (int k = 0; k < n; k++) {
      patches.add(kryo.readObject(in, PlacedPatch.class));
    }
    long[] ids = in.readLongs(Limits.readLength(in, Limits.MAX_ELEMENTS, "patch ids"));
    return Limits.validated("map transfer message",
        () -> new MapTransferMessage(session, step, destination, particle, patches, ids));
  }
}
