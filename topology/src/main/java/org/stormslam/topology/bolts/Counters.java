package org.stormslam.topology.bolts;

import com.codahale.metrics.Counter;
import java.util.LinkedHashMap;
import java.util.Map;
import org.apache.storm.task.TopologyContext;

/**
 * A component's event counters, registered as Storm metrics ({@code <prefix>.<name>}) so that
 * operators see them in the metrics consumers.
 */
final class Counters {

  private final Map<String, Counter> counters = new LinkedHashMap<>();

  Counters(TopologyContext context, String prefix, String... names) {
    for (String name : names) {
      counters.put(name, context.registerCounter(prefix + "." + name));
    }
  }

  void inc(String name) {
    counters.get(name).inc();
  }

  void add(String name, long n) {
    counters.get(name).inc(n);
  }
}
