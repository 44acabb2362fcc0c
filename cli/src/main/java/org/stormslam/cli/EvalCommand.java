package org.stormslam.cli;

import java.nio.file.Path;
import java.util.List;
import java.util.concurrent.Callable;
import org.stormslam.core.eval.Relation;
import org.stormslam.core.eval.RelationsMetric;
import org.stormslam.core.eval.RelationsResult;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.input.TrajectoryReader;
import org.stormslam.core.output.EvalPlotWriter;
import picocli.CommandLine.Command;
import picocli.CommandLine.Option;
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

  @Option(names = "--plot", paramLabel = "FILE.png",
      description = "also draw the trajectory and the error of each relation over time")
  Path plot;

  @Override
  public Integer call() throws Exception {
    List<StampedPose> poses = TrajectoryReader.readTum(trajectory);
    List<Relation> all = RelationsMetric.readRelations(relations);
    RelationsResult result = RelationsMetric.evaluate(poses, all, RelationsMetric.DEFAULT_TOLERANCE);
    spec.commandLine().getOut().println(result.format());
    if (plot != null) {
      EvalPlotWriter.write(poses,
          RelationsMetric.errors(poses, all, RelationsMetric.DEFAULT_TOLERANCE),
          trajectory.getFileName() + ": " + result.format().split(", over")[0], plot);
      spec.commandLine().getOut().println("plot: " + plot);
    }
    return 0;
  }
}
