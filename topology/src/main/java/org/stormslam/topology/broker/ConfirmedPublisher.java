package org.stormslam.topology.broker;

import com.rabbitmq.client.AMQP;
import com.rabbitmq.client.Channel;
import com.rabbitmq.client.Return;
import java.io.IOException;
import java.time.Duration;
import java.util.concurrent.ArrayBlockingQueue;
import java.util.concurrent.BlockingQueue;
import java.util.concurrent.TimeUnit;

/**
 * Mandatory publishing with a confirm wait bounded by the timeout, on a channel in confirm
 * mode: a message no queue takes, a nack and a lost broker are all errors, each named. One
 * publishing thread per channel.
 */
public final class ConfirmedPublisher {

  /** How long a nack waits for the return that may explain it. */
  private static final long RETURN_AFTER_NACK_MILLIS = 250;

  private final Channel channel;
  private final Duration timeout;
  private final BlockingQueue<Return> returns = new ArrayBlockingQueue<>(16);

  public ConfirmedPublisher(Channel channel, Duration timeout) throws IOException {
    this.channel = channel;
    this.timeout = timeout;
    channel.confirmSelect();
    channel.addReturnListener(returns::offer);
  }

  public Channel channel() {
    return channel;
  }

  /**
   * An unroutable mandatory message comes back as a return; RabbitMQ then acks it, Qpid nacks
   * it — and may send the nack before the return, so a nack waits a moment for a return, the
   * clearer report. The channel stays usable after a nack.
   */
  public void publish(String exchange, String key, AMQP.BasicProperties props, byte[] payload,
      String what) throws TransportException {
    returns.clear();
    boolean acked;
    try {
      channel.basicPublish(exchange, key, true, props, payload);
      acked = channel.waitForConfirms(timeout.toMillis());
    } catch (Exception e) {
      throw new TransportException(what + " failed: " + Amqp.describe(e), e);
    }
    Return r = returns.poll();
    if (r == null && !acked) {
      try {
        r = returns.poll(RETURN_AFTER_NACK_MILLIS, TimeUnit.MILLISECONDS);
      } catch (InterruptedException e) {
        Thread.currentThread().interrupt();
      }
    }
    if (r != null) {
      throw new TransportException(what + " was not routed: " + r.getReplyCode() + " "
          + r.getReplyText());
    }
    if (!acked) {
      throw new TransportException(what + " was refused by the broker");
    }
  }
}
