package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import org.stormslam.core.map.Patch;
import org.stormslam.core.map.PatchedGrid.PlacedPatch;

/** A patch with its lattice coordinates (signed: the lattice extends to negative indices). */
public final class PlacedPatchSerializer extends Serializer<PlacedPatch> {

  @Override
  public void write(Kryo kryo, Output out, PlacedPatch p) {
    out.writeVarInt(p.pi(), false);
    out.writeVarInt(p.pj(), false);
    kryo.writeObject(out, p.patch());
  }

  @Override
  public PlacedPatch read(Kryo kryo, Input in, Class<? extends PlacedPatch> type) {
    int pi = in.readVarInt(false);
    int pj = in.readVarInt(false);
    return new PlacedPatch(pi, pj, kryo.readObject(in, Patch.class));
  }
}
