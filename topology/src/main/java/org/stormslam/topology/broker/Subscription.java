package org.stormslam.topology.broker;

import com.rabbitmq.client.Channel;
import java.io.IOException;
import java.util.concurrent.TimeoutException;

/** A running consumer; closing it cancels the consumer and closes its channel. */
public final class Subscription implements AutoCloseable {

  private final Channel channel;
  private final String queue;

  Subscription(Channel channel, String queue) {
    this.channel = channel;
    this.queue = queue;
  }

  /** The queue consumed (server-named for broadcast subscriptions). */
  public String queue() {
    return queue;
  }

  @Override
  public void close() {
    if (channel.isOpen()) {
      try {
        channel.close();
      } catch (IOException | TimeoutException | RuntimeException e) {
        // the connection is going or gone: the consumer is gone with it
      }
    }
  }
}
