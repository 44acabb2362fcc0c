package org.stormslam.topology.testing;

import static org.junit.jupiter.api.Assertions.assertNotNull;

import java.nio.charset.StandardCharsets;
import java.time.Duration;
import java.util.concurrent.BlockingQueue;
import java.util.concurrent.TimeUnit;

/** Text messages through the byte sinks transports and sources fill. */
public final class Sinks {

  private Sinks() {}

  public static byte[] bytes(String s) {
    return s.getBytes(StandardCharsets.UTF_8);
  }

  /** The next message in {@code sink} as text; fails when none arrives within the timeout. */
  public static String next(BlockingQueue<byte[]> sink, Duration timeout)
      throws InterruptedException {
    byte[] b = sink.poll(timeout.toMillis(), TimeUnit.MILLISECONDS);
    assertNotNull(b, "nothing arrived within " + timeout);
    return new String(b, StandardCharsets.UTF_8);
  }
}
