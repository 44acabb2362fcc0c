package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.KryoException;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import org.stormslam.core.map.Patch;

/**
 * A patch's accumulators, compactly: counts as variable-length ints (most cells are 0 or small,
 * one byte each), and the mean hit offsets only of cells with hits, as raw floats (a cell
 * without hits has mean (0, 0): only a hit moves it). A sparse patch takes about 2 KB instead
 * of the 16 KB of its arrays. Decoding goes through {@link Patch#of}, which checks the counts
 * and yields a frozen patch.
 */
public final class PatchSerializer extends Serializer<Patch> {

  @Override
  public void write(Kryo kryo, Output out, Patch p) {
    int[] hits = p.hitsCopy();
    float[] meanX = p.meanXCopy();
    float[] meanY = p.meanYCopy();
    out.writeLong(p.id());
    out.writeInts(p.visitsCopy(), 0, Patch.CELLS, true);
    out.writeInts(hits, 0, Patch.CELLS, true);
    for (int c = 0; c < Patch.CELLS; c++) {
      if (hits[c] > 0) {
        out.writeFloat(meanX[c]);
        out.writeFloat(meanY[c]);
      } else if (meanX[c] != 0 || meanY[c] != 0) {
        throw new KryoException("patch " + p.id() + ": cell " + c + " has a mean but no hits");
      }
    }
  }

  @Override
  public Patch read(Kryo kryo, Input in, Class<? extends Patch> type) {
    long id = in.readLong();
    int[] visits = in.readInts(Patch.CELLS, true);
    int[] hits = in.readInts(Patch.CELLS, true);
    float[] meanX = new float[Patch.CELLS];
    float[] meanY = new float[Patch.CELLS];
    for (int c = 0; c < Patch.CELLS; c++) {
      if (hits[c] > 0) {
        meanX[c] = in.readFloat();
        meanY[c] = in.readFloat();
      }
    }
    return Limits.validated("patch", () -> Patch.of(id, visits, hits, meanX, meanY));
  }
}
