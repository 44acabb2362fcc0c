package org.stormslam.core.wire;

import java.io.IOException;
import java.nio.ByteBuffer;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.List;

/** Reads a wire-format scan file: scan frames back to back, nothing else. */
public final class WireScanFileReader {

  private WireScanFileReader() {}

  /**
   * All frames of the file, in order. A bad frame raises {@link WireFormatException} naming the
   * file and the byte offset of the frame; any non-scan frame is {@code unknown_type}.
   */
  public static List<ScanFrame> read(Path path) throws IOException {
    ByteBuffer all = ByteBuffer.wrap(Files.readAllBytes(path));
    List<ScanFrame> frames = new ArrayList<>();
    while (all.hasRemaining()) {
      int start = all.position();
      try {
        long length = WireCodec.checkHeader(all);
        int end = (int) Math.min(all.limit(), start + WireFormat.HEADER_SIZE + length);
        WireMessage m = WireCodec.decode(all.duplicate().position(start).limit(end));
        if (!(m instanceof ScanFrame s)) {
          throw new WireFormatException(
              WireFormatException.Kind.UNKNOWN_TYPE,
              "a scan file holds only scan frames, found " + m.getClass().getSimpleName());
        }
        frames.add(s);
        all.position(end);
      } catch (WireFormatException e) {
        throw new WireFormatException(
            e.kind(), path + ": frame at byte " + start + ": " + e.reason());
      }
    }
    return frames;
  }
}
