package org.stormslam.cli;

import java.nio.file.Path;
import java.util.concurrent.Callable;
import org.stormslam.core.eval.RelationsMetric;
import org.stormslam.core.eval.RelationsResult;
import org.stormslam.core.input.TrajectoryReader;
import picocli.CommandLine.Command;
import picocli.CommandLine.Parameters;
import picocli.CommandLine.Spec;
import picocli.CommandLine.Model.CommandSpec;

/** {@code stormslam eval TRAJECTORY RELATIONS}: the ground-truth relations metric. */
@Command(
    name = "eval",
    mixinStandardHelpOptions = true,
    description = "Error of a TUM trajectory against a Freiburg relations file.")
final class EvalCommand implements Callable<Integer> {

  @Spec CommandSpec spec;

  @Parameters(index = "0", paramLabel = "TRAJECTORY", description = "TUM trajectory file")
  Path trajectory;

  @Parameters(index = "1", paramLabel = "RELATIONS", description = "relations file")
  Path relations;

  @Override
  public Integer call() throws Exception {
    RelationsResult result =
        RelationsMetric.evaluate(TrajectoryReader.readTum(trajectory), relations);
    spec.commandLine().getOut().println(result.format());
    return 0;
  }
}
