package org.stormslam.core.wire;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertNotNull;

import com.code_intelligence.jazzer.api.FuzzedDataProvider;
import com.code_intelligence.jazzer.junit.FuzzTest;
import java.nio.ByteBuffer;
import java.nio.ByteOrder;
import org.junit.jupiter.api.Timeout;

/**
 * Fuzz targets of the wire decoder (tools/fuzz.sh runs them for a time budget; the regular
 * build runs them on their corpus: testdata/wire/*.bin, copied beside this class by the build,
 * and the regression inputs in src/test/resources/.../WireCodecFuzzTestInputs/). Any bytes
 * either decode, to a message whose encoding decodes and encodes to itself, or are refused with
 * a {@link WireFormatException}: any other exception, a hang (the timeout) or an allocation out
 * of proportion to the input (an OutOfMemoryError under tools/fuzz.sh's small heap) is a
 * finding.
 */
@Timeout(60)
class WireCodecFuzzTest {

  @FuzzTest
  void anyFrame(byte[] bytes) {
    decodeOrRefuse(bytes);
  }

  /**
   * A well-formed header of any version and message type around fuzzed bytes: reaches the body
   * decoders of every kind without first having to guess a consistent length field.
   */
  @FuzzTest
  void anyBody(FuzzedDataProvider data) {
    int version = data.consumeInt(WireFormat.VERSION_1, WireFormat.VERSION);
    int type = data.consumeInt(WireFormat.TYPE_SCAN, WireFormat.TYPE_SCAN_REFUSAL);
    byte[] body = data.consumeRemainingAsBytes();
    ByteBuffer frame = ByteBuffer.allocate(WireFormat.HEADER_SIZE + body.length)
        .order(ByteOrder.LITTLE_ENDIAN);
    frame.put(WireFormat.MAGIC).putShort((short) version).putShort((short) type);
    frame.putInt(body.length).put(body);
    decodeOrRefuse(frame.array());
  }

  private static void decodeOrRefuse(byte[] bytes) {
    WireMessage message;
    try {
      message = WireCodec.decode(bytes);
    } catch (WireFormatException refused) {
      assertNotNull(refused.kind());
      return;
    }
    byte[] encoded = WireCodec.encode(message);
    try {
      assertArrayEquals(encoded, WireCodec.encode(WireCodec.decode(encoded)),
          "a decoded message re-encodes to a frame that decodes to the same message");
    } catch (WireFormatException e) {
      throw new AssertionError("the encoding of a decoded message is refused: " + e.getMessage(), e);
    }
  }
}
