package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.KryoException;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import org.stormslam.core.filter.ParticleValue;
import org.stormslam.core.filter.TrajectoryNode;
import org.stormslam.core.geometry.Pose2D;

/**
 * A particle's value with only the head of its trajectory: the node of the latest processed
 * reading (readingIndex, stamp, pose), decoded with a null parent.
 *
 * <p>Why no path and no parent id: the node's identity is (step, particle index) and its parent
 * is old particle {@code parentOfParticle[index]} of the previous step's assignment, which the
 * resampler computed itself. The resampler, which sees every particle's head every step, keeps
 * the whole tree; tasks need only the head to extend it. So a value stays ~80 bytes however long
 * the run, instead of growing with the trajectory.
 */
public final class ParticleValueSerializer extends Serializer<ParticleValue> {

  public ParticleValueSerializer() {
    setImmutable(true);
  }

  @Override
  public void write(Kryo kryo, Output out, ParticleValue v) {
    out.writeVarInt(v.index(), true);
    kryo.writeObject(out, v.pose());
    out.writeDouble(v.logWeight());
    out.writeDouble(v.weightSum());
    TrajectoryNode node = v.node();
    out.writeBoolean(node != null);
    if (node != null) {
      out.writeVarInt(node.readingIndex(), true);
      out.writeDouble(node.stamp());
      kryo.writeObject(out, node.pose());
    }
  }

  @Override
  public ParticleValue read(Kryo kryo, Input in, Class<? extends ParticleValue> type) {
    int index = in.readVarInt(true);
    if (index < 0 || index >= Limits.MAX_ELEMENTS) {
      throw new KryoException("particle index " + index + " outside [0, " + Limits.MAX_ELEMENTS + ")");
    }
    Pose2D pose = kryo.readObject(in, Pose2D.class);
    double logWeight = in.readDouble();
    double weightSum = in.readDouble();
    TrajectoryNode node = null;
    if (in.readBoolean()) {
      int readingIndex = in.readVarInt(true);
      if (readingIndex < 0) {
        throw new KryoException("negative reading index: " + readingIndex);
      }
      node = new TrajectoryNode(null, readingIndex, in.readDouble(), kryo.readObject(in, Pose2D.class));
    }
    return new ParticleValue(index, pose, logWeight, weightSum, node);
  }
}
