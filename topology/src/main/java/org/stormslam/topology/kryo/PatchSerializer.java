package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import org.stormslam.core.map.Patch;

/**
 * A patch's accumulators: counts as variable-length ints (most cells are 0 or small, one byte
 * each), mean offsets as raw floats. Decoding goes through {@link Patch#of}, which checks the
 * counts and yields a frozen patch.
 */
public final class PatchSerializer extends Serializer<Patch> {

  @Override
  public void write(Kryo kryo, Output out, Patch p) {
    out.writeLong(p.id());
    out.writeInts(p.visitsCopy(), 0, Patch.CELLS, true);
    out.writeInts(p.hitsCopy(), 0, Patch.CELLS, true);
    out.writeFloats(p.meanXCopy(), 0, Patch.CELLS);
    out.writeFloats(p.meanYCopy(), 0, Patch.CELLS);
  }

  @Override
  public Patch read(Kryo kryo, Input in, Class<? extends Patch> type) {
    long id = in.readLong();
    int[] visits = in.readInts(Patch.CELLS, true);
    int[] hits = in.readInts(Patch.CELLS, true);
    float[] meanX = in.readFloats(Patch.CELLS);
    float[] meanY = in.readFloats(Patch.CELLS);
    return Limits.validated("patch", () -> Patch.of(id, visits, hits, meanX, meanY));
  }
}
