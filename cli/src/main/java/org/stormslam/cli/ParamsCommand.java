package org.stormslam.cli;

import java.io.PrintWriter;
import java.util.concurrent.Callable;
import org.stormslam.core.config.Parameter;
import picocli.CommandLine.Command;
import picocli.CommandLine.Model.CommandSpec;
import picocli.CommandLine.Spec;

/** {@code stormslam params}: every parameter with its default and range, as a Markdown table. */
@Command(
    name = "params",
    mixinStandardHelpOptions = true,
    description = "List every parameter (Markdown table; the README's table is this output).")
final class ParamsCommand implements Callable<Integer> {

  @Spec CommandSpec spec;

  @Override
  public Integer call() {
    PrintWriter out = spec.commandLine().getOut();
    out.println("| parameter | default | range | meaning |");
    out.println("|---|---|---|---|");
    for (Parameter p : Parameter.values()) {
      out.printf("| `%s` | %s | %s … %s | %s |%n", p.name(), number(p, p.defaultValue()),
          number(p, p.min()), number(p, p.max()), p.description());
    }
    return 0;
  }

  private static String number(Parameter p, double v) {
    if (Double.isNaN(v)) {
      return "from the laser";
    }
    if (p.integral() || v == Math.rint(v) && Math.abs(v) < 1e15) {
      return Long.toString((long) v);
    }
    return Double.toString(v);
  }
}
