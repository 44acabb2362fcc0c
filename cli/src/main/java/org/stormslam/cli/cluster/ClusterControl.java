package org.stormslam.cli.cluster;

import java.time.Duration;
import java.util.List;
import java.util.Map;
import java.util.Set;
import java.util.concurrent.Callable;
import java.util.stream.Collectors;
import org.apache.storm.generated.ClusterSummary;
import org.apache.storm.generated.ExecutorSummary;
import org.apache.storm.generated.KillOptions;
import org.apache.storm.generated.Nimbus;
import org.apache.storm.generated.NimbusSummary;
import org.apache.storm.generated.NotAliveException;
import org.apache.storm.generated.SupervisorSummary;
import org.apache.storm.generated.TopologyInfo;
import org.apache.storm.generated.TopologySummary;
import org.apache.storm.utils.NimbusClient;
import org.apache.storm.utils.Utils;
import org.stormslam.topology.checkpoint.Checkpoints;
import org.stormslam.topology.checkpoint.RedisCheckpointStore;
import picocli.CommandLine;
import picocli.CommandLine.Command;
import picocli.CommandLine.Option;
import picocli.CommandLine.Parameters;

/**
 * The few {@code storm} CLI commands stormslam needs, against the Nimbus of the Storm
 * configuration on the classpath. Exit codes: 0 done, 1 Nimbus refused or a wait ran out,
 * 2 bad arguments, 3 Nimbus unreachable.
 */
@Command(
    name = "ClusterControl",
    mixinStandardHelpOptions = true,
    description = "List, kill and wait for topologies on a Storm cluster.",
    subcommands = {ClusterControl.ListCommand.class, ClusterControl.KillCommand.class,
        ClusterControl.WaitActiveCommand.class, ClusterControl.SlotsCommand.class,
        ClusterControl.SessionsCommand.class})
public final class ClusterControl {

  private static final long POLL_MS = 500;

  public static void main(String[] args) {
    System.exit(run(args));
  }

  /** Runs one command (e.g. {@code "kill", NAME}) and returns its exit code. */
  static int run(String... args) {
    CommandLine cli = new CommandLine(new ClusterControl());
    cli.setExecutionExceptionHandler((e, line, parsed) -> {
      line.getErr().println("ClusterControl: " + rootMessage(e));
      return 3;
    });
    return cli.execute(args);
  }

  /** Runs {@code action} with a client of the configured Nimbus. */
  private static int withNimbus(NimbusAction action) throws Exception {
    Map<String, Object> conf = Utils.readStormConfig();
    try (NimbusClient client = NimbusClient.getConfiguredClient(conf, 10_000)) {
      return action.run(client.getClient());
    }
  }

  private interface NimbusAction {
    int run(Nimbus.Iface nimbus) throws Exception;
  }

  private static String rootMessage(Throwable e) {
    Throwable t = e;
    while (t.getCause() != null && t.getCause() != t) {
      t = t.getCause();
    }
    String nimbus = "Nimbus " + Utils.readStormConfig().get("nimbus.seeds") + ":"
        + Utils.readStormConfig().get("nimbus.thrift.port");
    return nimbus + ": " + (t == e ? e.toString() : e + " (" + t + ")");
  }

  @Command(name = "list", description = "topologies: name, status, workers, executors, uptime")
  static final class ListCommand implements Callable<Integer> {
    @Override
    public Integer call() throws Exception {
      return withNimbus(nimbus -> {
        List<TopologySummary> all = nimbus.getTopologySummaries();
        if (all.isEmpty()) {
          System.out.println("no topologies running");
          return 0;
        }
        System.out.printf("%-24s %-10s %7s %9s %7s  %s%n",
            "NAME", "STATUS", "WORKERS", "EXECUTORS", "UPTIME", "ID");
        for (TopologySummary t : all) {
          System.out.printf("%-24s %-10s %7d %9d %6ds  %s%n", t.get_name(), t.get_status(),
              t.get_num_workers(), t.get_num_executors(), t.get_uptime_secs(), t.get_id());
        }
        return 0;
      });
    }
  }

  @Command(name = "kill", description = "kill a topology and wait until Nimbus has removed it")
  static final class KillCommand implements Callable<Integer> {
    @Parameters(paramLabel = "NAME") String name;

    @Option(names = "--wait", paramLabel = "S", defaultValue = "0",
        description = "seconds Storm waits between deactivating and killing (default: 0)")
    int waitSecs;

    @Option(names = "--timeout", paramLabel = "S", defaultValue = "60",
        description = "give up waiting for the removal after S s beyond --wait (default: 60)")
    int timeoutSecs;

    @Override
    public Integer call() throws Exception {
      return withNimbus(nimbus -> {
        KillOptions options = new KillOptions();
        options.set_wait_secs(waitSecs);
        try {
          nimbus.killTopologyWithOpts(name, options);
        } catch (NotAliveException e) {
          System.out.println("no topology named " + name);
          return 0;
        }
        return await(waitSecs + timeoutSecs, () -> find(nimbus, name) == null
            ? new Look(true, "killed " + name) : new Look(false, name + " still listed"));
      });
    }
  }

  @Command(name = "wait-active",
      description = "wait until a topology is ACTIVE and its workers report every executor running")
  static final class WaitActiveCommand implements Callable<Integer> {
    @Parameters(paramLabel = "NAME") String name;

    @Option(names = "--timeout", paramLabel = "S", defaultValue = "120",
        description = "give up after S seconds (default: ${DEFAULT-VALUE})")
    int timeoutSecs;

    @Override
    public Integer call() throws Exception {
      return withNimbus(nimbus -> await(timeoutSecs, () -> {
          TopologySummary t = find(nimbus, name);
          if (t == null) {
            return new Look(false, name + " is not submitted");
          }
          int up = runningExecutors(nimbus, t);
          return new Look("ACTIVE".equals(t.get_status()) && t.get_num_executors() > 0
              && up == t.get_num_executors(), name + " " + t.get_status() + ", " + up + "/"
              + t.get_num_executors() + " executors running on " + t.get_num_workers()
              + " worker(s)");
        }));
    }
  }

  @Command(name = "slots",
      description = "the leading Nimbus and the supervisors' worker slots (used/total)")
  static final class SlotsCommand implements Callable<Integer> {
    @Option(names = "--at-least", paramLabel = "N", defaultValue = "0",
        description = "wait until Nimbus leads and sees at least N slots")
    int atLeast;

    @Option(names = "--timeout", paramLabel = "S", defaultValue = "60",
        description = "give up after S seconds (default: ${DEFAULT-VALUE})")
    int timeoutSecs;

    @Override
    public Integer call() throws Exception {
      return withNimbus(nimbus -> await(timeoutSecs, () -> {
          ClusterSummary c = nimbus.getClusterInfo();
          String leader = null;
          for (NimbusSummary n : c.get_nimbuses()) {
            if (n.is_isLeader()) {
              leader = n.get_host() + ":" + n.get_port();
            }
          }
          int total = 0;
          int used = 0;
          for (SupervisorSummary s : c.get_supervisors()) {
            total += s.get_num_workers();
            used += s.get_num_used_workers();
          }
          return new Look(leader != null && total >= atLeast,
              String.format("Nimbus leader %s; %d supervisor(s), %d/%d slots used",
                  leader == null ? "none" : leader, c.get_supervisors_size(), used, total));
        }));
    }
  }

  @Command(name = "sessions",
      description = "the sessions in the checkpoint store: last complete checkpoint, the tasks"
          + " it holds, scans logged, bytes")
  static final class SessionsCommand implements Callable<Integer> {
    @Option(names = "--redis", paramLabel = "URL", required = true,
        description = "the checkpoint store (redis://[:PASSWORD@]HOST:PORT/DB)")
    String redis;

    @Override
    public Integer call() {
      Checkpoints checkpoints = Checkpoints.of(RedisCheckpointStore.of(redis,
          Duration.ofSeconds(5)), Checkpoints.DEFAULT_INTERVAL);
      Set<String> sessions = checkpoints.store().sessions();
      if (sessions.isEmpty()) {
        System.out.println("no sessions in the checkpoint store");
        return 0;
      }
      System.out.printf("%-44s %10s %-10s %7s %9s%n", "SESSION", "CHECKPOINT", "TASKS",
          "SCANS", "MB");
      for (String session : sessions) {
        Checkpoints.Status s = checkpoints.status(session);
        System.out.printf("%-44s %10s %-10s %7d %9.1f%n", session,
            s.lastComplete() == Checkpoints.START ? "none" : Long.toString(s.lastComplete()),
            s.liveTasks().isEmpty() ? "-" : s.liveTasks().stream().map(String::valueOf)
                .collect(Collectors.joining(",")), s.scansLogged(), s.bytes() / 1e6);
      }
      return 0;
    }
  }

  /** One look at the cluster: whether the awaited state is reached, and what was seen. */
  private record Look(boolean done, String seen) {}

  private interface Probe {
    Look look() throws Exception;
  }

  /**
   * Looks every {@link #POLL_MS} until done or {@code timeoutSecs} have passed, then prints the
   * last look: exit code 0 when done, 1 (on stderr) when it gave up.
   */
  private static int await(int timeoutSecs, Probe probe) throws Exception {
    long start = System.currentTimeMillis();
    long deadline = start + timeoutSecs * 1000L;
    Look last = probe.look();
    while (!last.done() && System.currentTimeMillis() < deadline) {
      Thread.sleep(POLL_MS);
      last = probe.look();
    }
    double seconds = (System.currentTimeMillis() - start) / 1e3;
    if (last.done()) {
      System.out.printf("%s (%.1f s)%n", last.seen(), seconds);
      return 0;
    }
    System.err.printf("ClusterControl: gave up after %.0f s: %s%n", seconds, last.seen());
    return 1;
  }

  private static TopologySummary find(Nimbus.Iface nimbus, String name) throws Exception {
    for (TopologySummary t : nimbus.getTopologySummaries()) {
      if (t.get_name().equals(name)) {
        return t;
      }
    }
    return null;
  }

  /**
   * Executors whose worker has reported them running (uptime > 0). Workers report every
   * {@code executor.metrics.frequency.secs} (60 s by default; tools/cluster.sh sets 2).
   */
  private static int runningExecutors(Nimbus.Iface nimbus, TopologySummary t) throws Exception {
    TopologyInfo info;
    try {
      info = nimbus.getTopologyInfo(t.get_id());
    } catch (NotAliveException e) {
      return 0;
    }
    int n = 0;
    for (ExecutorSummary e : info.get_executors()) {
      if (e.get_uptime_secs() > 0) {
        n++;
      }
    }
    return n;
  }
}
