package org.stormslam.topology.transport;

import java.util.Map;

/**
 * Which {@link ParticleTransport} a topology's bolts use, from its Storm configuration:
 * {@code stormslam.transport} = {@code amqp} (the default: the broker of the settings' URL) or
 * {@code memory} (in-JVM, one worker only), and {@code stormslam.transport.faults} = a
 * {@link FaultPlan} to inject faults into every participant's sends (tests, drills).
 */
public final class ParticleTransports {

  public static final String KEY_TRANSPORT = "stormslam.transport";
  public static final String KEY_FAULTS = "stormslam.transport.faults";

  private ParticleTransports() {}

  /**
   * The opener for participant {@code participant} (a task id, −1 for the resampler) of a
   * topology whose broker is {@code amqpUrl}.
   */
  public static ParticleTransport.Opener opener(Map<String, Object> stormConf, String amqpUrl,
      long participant) {
    Object kind = stormConf.getOrDefault(KEY_TRANSPORT, "amqp");
    ParticleTransport.Opener base = switch (String.valueOf(kind)) {
      case "amqp" -> (session, tasks, timeout) ->
          AmqpParticleTransport.open(amqpUrl, session, tasks, timeout);
      case "memory" -> (session, tasks, timeout) ->
          InMemoryParticleTransport.open(session, tasks);
      default -> throw new IllegalArgumentException(KEY_TRANSPORT + ": unknown transport '"
          + kind + "' (amqp or memory)");
    };
    Object faults = stormConf.get(KEY_FAULTS);
    if (faults == null) {
      return base;
    }
    FaultPlan plan = FaultPlan.parse(String.valueOf(faults));
    return (session, tasks, timeout) ->
        new FaultInjectingTransport(base.open(session, tasks, timeout), plan, participant);
  }
}
