package org.stormslam.topology.bolts;

import java.util.ArrayList;
import java.util.Iterator;
import java.util.LinkedHashMap;
import java.util.List;
import java.util.Map;
import java.util.function.Consumer;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.topology.spout.LaserScanSpout;

/**
 * A bolt's state of each session it serves, by session id. The spout serves up to {@code
 * stormslam.sessions.max} sessions at once and says when each is over; this holds twice that
 * many, so that a session whose end never reached the bolt (its tuple lost with a worker) cannot
 * pile up: past the bound the session used longest ago is forgotten (closed, one WARN line).
 */
final class SessionStates<T> {

  private static final Logger LOG = LoggerFactory.getLogger(SessionStates.class);

  private final String owner;
  private final Consumer<T> close;
  private final int capacity;
  /** In access order: the first entry is the session used longest ago. */
  private final LinkedHashMap<String, T> states = new LinkedHashMap<>(16, 0.75f, true);

  /**
   * @param owner names the bolt in the log line
   * @param close frees what a state holds (queues, consumers), when it is ended or forgotten
   */
  SessionStates(Map<String, Object> conf, String owner, Consumer<T> close) {
    this.owner = owner;
    this.close = close;
    this.capacity = 2 * ((Number) conf.getOrDefault(LaserScanSpout.KEY_MAX_SESSIONS,
        LaserScanSpout.DEFAULT_MAX_SESSIONS)).intValue();
  }

  /** The session's state, or null. */
  T get(String session) {
    return states.get(session);
  }

  void put(String session, T state) {
    T before = states.put(session, state);
    if (before != null && before != state) {
      close.accept(before);
    }
    if (states.size() > capacity) {
      Iterator<Map.Entry<String, T>> eldest = states.entrySet().iterator();
      Map.Entry<String, T> e = eldest.next();
      eldest.remove();
      LOG.warn("{}: more than {} sessions held: forgetting session {}, used longest ago (its end"
          + " did not arrive)", owner, capacity, e.getKey());
      close.accept(e.getValue());
    }
  }

  /** Ends the session here: its state is closed and forgotten; whether there was one. */
  boolean end(String session) {
    T state = states.remove(session);
    if (state != null) {
      close.accept(state);
    }
    return state != null;
  }

  /** Forgets the session's state without closing it (a fault injection: the state is lost). */
  void lose(String session) {
    states.remove(session);
  }

  /** Every state, oldest use first (a copy: the caller may end sessions meanwhile). */
  List<T> all() {
    return new ArrayList<>(states.values());
  }

  void closeAll() {
    states.values().forEach(close);
    states.clear();
  }
}
