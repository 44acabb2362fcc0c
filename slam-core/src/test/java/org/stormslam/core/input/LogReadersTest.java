package org.stormslam.core.input;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.List;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.io.TempDir;
import org.stormslam.core.input.LogReaders.Format;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.TestData;
import org.stormslam.core.wire.WireFormatException;

class LogReadersTest {

  @TempDir Path dir;

  private Format detect(String text) throws IOException {
    return LogReaders.detect(TestData.write(dir, "log", text));
  }

  @Test
  void carmenIsRecognisedByCommentOrMessageName() throws IOException {
    assertEquals(Format.CARMEN, detect("# CARMEN log\n"));
    assertEquals(Format.CARMEN, detect("\n  \nPARAM robot_use_laser on nohost 0\n"));
    assertEquals(Format.CARMEN, detect("ODOM 0 0 0 0 0 0 1 nohost 0\n"));
    assertEquals(Format.CARMEN, detect("FLASER 1 2 0 0 0 0 0 0 1 nohost 1\n"));
    assertEquals(Format.CARMEN, detect("ROBOTLASER1 0\n"));
  }

  @Test
  void csvOfNumbersIsSimbad() throws IOException {
    assertEquals(Format.SIMBAD_CSV, detect("100.0,0.1,-1.57\n"));
  }

  @Test
  void magicBytesMeanWireFormat() throws IOException {
    Path file = dir.resolve("scans.bin");
    Files.write(file, new byte[] {'S', 'S', 'L', 'M', 0, 1, (byte) 0xff});
    assertEquals(Format.WIRE, LogReaders.detect(file));
    String msg = assertThrows(WireFormatException.class, () -> LogReaders.read(file)).getMessage();
    assertTrue(msg.contains(file + ": frame at byte 0"), msg);
  }

  @Test
  void wireScanFileReadsAsTheSameReadingsAsItsLog() throws IOException {
    Path bin = TestData.repoRoot().resolve("testdata/readers/aces_300.bin");
    List<LaserReading> fromWire = LogReaders.read(bin);
    List<LaserReading> fromLog = LogReaders.read(TestData.shipped("aces_300.clf"));
    assertEquals(fromLog.size(), fromWire.size());
    for (int i = 0; i < fromLog.size(); i++) {
      assertArrayEquals(fromLog.get(i).ranges(), fromWire.get(i).ranges(), "reading " + i);
      assertEquals(fromLog.get(i).odometry(), fromWire.get(i).odometry(), "reading " + i);
    }
  }

  @Test
  void readDispatchesOnContent() throws IOException {
    Path carmen = TestData.write(dir, "a.txt", "FLASER 2 1 2 0 0 0 0 0 0 1 nohost 1\n");
    Path simbad = TestData.write(dir, "b.clf", "10, 0.1, -1, 0, 1, 0, 0, 0, 1, 2\n");
    assertEquals(0.0, LogReaders.read(simbad).get(0).stamp(), "Simbad stamps are indices");
    assertEquals(1.0, LogReaders.read(carmen).get(0).stamp());
  }

  @Test
  void unrecognisableOrEmptyFilesAreErrors() {
    Path other = TestData.write(dir, "x", "\nhello world\n");
    assertEquals(other + ":2: not a bag, CARMEN log, Simbad CSV or wire file ('hello world' is"
            + " neither a CARMEN message name nor a number)",
        assertThrows(LogFormatException.class, () -> LogReaders.read(other)).getMessage());
    Path empty = TestData.write(dir, "empty", "\n\n");
    assertEquals(empty + ": empty file: not a bag, CARMEN log, Simbad CSV or wire file",
        assertThrows(LogFormatException.class, () -> LogReaders.read(empty)).getMessage());
  }

  @Test
  void binaryThatIsNotUtf8IsAnErrorNotACrash() throws IOException {
    Path file = dir.resolve("junk");
    Files.write(file, new byte[] {(byte) 0xc3, (byte) 0x28, '\n'});
    assertEquals(file + ":1: not a bag, CARMEN log, Simbad CSV or wire file (not UTF-8 text)",
        assertThrows(LogFormatException.class, () -> LogReaders.read(file)).getMessage());
  }

  @Test
  void aCarmenLogWithBadBytesFurtherOnIsStillACarmenLog() throws IOException {
    Path file = dir.resolve("log");
    Files.write(file, new byte[] {'#', ' ', 'x', '\n', 'F', 'L', (byte) 0xc3, (byte) 0x28, '\n'});
    assertEquals(Format.CARMEN, LogReaders.detect(file));
    assertTrue(assertThrows(LogFormatException.class, () -> LogReaders.read(file))
        .getMessage().endsWith(": not UTF-8 text (at or after this line)"));
  }

  @Test
  void bagsAreRecognisedButNotReadHere() throws IOException {
    Path bag = dir.resolve("scans.dat");
    Files.writeString(bag, "#ROSBAG V2.0\n");
    assertEquals(Format.BAG, LogReaders.detect(bag));
    assertEquals(bag + ": a ROS bag: convert it first (./stormslam convert BAG FILE.bin)",
        assertThrows(LogFormatException.class, () -> LogReaders.read(bag)).getMessage());
  }
}
