package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.KryoException;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import org.stormslam.core.wire.WireCodec;
import org.stormslam.core.wire.WireFormat;
import org.stormslam.core.wire.WireFormatException;
import org.stormslam.core.wire.WireMessage;

/**
 * Replies to the gateway travel inside the topology in their wire encoding: one format, one
 * validation (the wire codec's), and the bytes the send bolts publish are exactly these.
 */
public final class WireMessageSerializer extends Serializer<WireMessage> {

  public WireMessageSerializer() {
    setImmutable(true);
  }

  @Override
  public void write(Kryo kryo, Output out, WireMessage m) {
    byte[] bytes = WireCodec.encode(m);
    Limits.writeLength(out, bytes.length);
    out.writeBytes(bytes);
  }

  @Override
  public WireMessage read(Kryo kryo, Input in, Class<? extends WireMessage> type) {
    int n = Limits.readLength(in, WireFormat.MAX_FRAME_BYTES, "wire frame");
    WireMessage m;
    try {
      m = WireCodec.decode(in.readBytes(n));
    } catch (WireFormatException e) {
      throw new KryoException("invalid wire frame: " + e.getMessage(), e);
    }
    if (!type.isInstance(m)) {
      throw new KryoException("expected " + type.getSimpleName() + ", got "
          + m.getClass().getSimpleName());
    }
    return m;
  }
}
