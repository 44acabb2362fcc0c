"""The scaling model of `bench paper` (tools/bench_paper.py): time per reading against the number
of ScanMatcher tasks, fitted to what TopologyBenchmark measures and used to predict other
machines (tools/test_scaling_model.py specifies it)."""

from __future__ import annotations

import math
import statistics
from dataclasses import dataclass


@dataclass
class Run:
    """One row of TopologyBenchmark (a p = N row) or one `map --cluster` run, per processed reading."""

    p: int
    steps: int
    median_ms: float
    compute_max_ms: float
    compute_mean_ms: float
    io_ms: float
    imbalance_ms: float
    gc_ms: float
    resamplings: int
    bytes_per_resampling: float
    evaluations_mean: float
    evaluations_sd: float
    # CPU per reading of the tasks' threads and of the rest of the JVM, and the JIT's part of the
    # rest (local mode; NaN where not measured: the cluster's runs, older CSVs)
    task_cpu_ms: float = math.nan
    other_cpu_ms: float = math.nan
    jit_ms: float = math.nan
    # the speed-up over the serial core (local mode: the median of the rounds')
    speedup: float = math.nan


@dataclass
class LocalBench:
    serial_ms: float
    serial_evaluations: tuple[float, float]
    probe: float
    runs: dict[int, Run]
    # the serial core's thread and the rest of the JVM meanwhile, CPU ms per reading
    serial_cpu: tuple[float, float] = (math.nan, math.nan)
    # the CPUs it ran on (0: not recorded)
    cpus: int = 0


@dataclass
class ScalingModel:
    """Time per reading against the number of ScanMatcher tasks p:

        T(p) = max(c·N / p, (c·N + r(p)) / cores) + σ·sqrt(2·(N/p)·ln p) + io(p) + φ·B(p) / W

    c: compute per particle and reading (the p = 1 run's task compute / N); cores: the CPUs
    there are (here the machine's two, on the paper's cluster one per task: c·N and r(p) are
    CPU time, and the runs' CPU ÷ time shows both CPUs busy where the two-thread probe, a pure
    arithmetic loop whose two threads slow each other down, reads 1.5–1.9); r(p) = r_a +
    r_b·p: the CPU per reading beyond the particles' own — the other bolts, Storm's, the
    broker's and ZooKeeper's threads, the JIT, the GC, the tasks' tuple handling — which shares
    the cores with the tasks (fitted to the measured task and other CPU less c·N); so a task is
    never faster than its own particles' compute, and all the work of a reading must fit into
    the cores. The second term is the expected lead of the slowest of p tasks, each the sum of
    N/p particle costs of standard deviation σ (fitted to the imbalance measured with no more
    tasks than cores); io(p) = a + b·p (fitted to the measured I/O per step); φ: resamplings per
    step; B(p) = β·N·(1 − 1/p): bytes of maps moved per resampling (a particle's copy lands on
    another task with probability 1 − 1/p; β fitted); W: bandwidth.
    """

    c: float
    sigma: float
    io_a: float
    io_b: float
    phi: float
    beta: float
    rest_a: float = 0.0
    rest_b: float = 0.0

    def predict(self, p: int, n: int, cores: float, bandwidth: float, c: float | None = None) -> float:
        c = self.c if c is None else c
        # the spread of a particle's cost scales with its cost
        sigma = self.sigma * c / self.c if self.c > 0 else self.sigma
        lead = sigma * math.sqrt(2 * (n / p) * math.log(p)) if p > 1 else 0.0
        transfer = self.phi * self.beta * n * (1 - 1 / p) / bandwidth
        rest = max(0.0, self.rest_a + self.rest_b * p)  # a fitted line may cross zero
        compute = max(c * n / p, (c * n + rest) / cores)
        return compute + lead + self.io_a + self.io_b * p + transfer

    @staticmethod
    def fit(bench: LocalBench, n: int, cores: int, transfers: LocalBench | None = None) -> "ScalingModel":
        """Fitted to `bench`, measured on `cores` CPUs; β to the resamplings of `transfers` (e.g. a
        run that resamples at every step) when given, since a short run may not resample at all."""
        runs = sorted(bench.runs.values(), key=lambda r: r.p)
        # the compute of one task holding every particle: measured in the same run as the others
        c = (bench.runs[1].compute_mean_ms if 1 in bench.runs else bench.serial_ms) / n
        # σ: least squares of imbalance = σ·sqrt(2 (N/p) ln p) over the runs with 1 < p ≤ the
        # cores (beyond, the imbalance is the scheduler's time-slicing of the tasks, not the spread
        # of the particles' costs); over all p > 1 when there is none
        spread = [r for r in runs if 1 < r.p <= cores] or [r for r in runs if r.p > 1]
        xs = [(math.sqrt(2 * (n / r.p) * math.log(r.p)), r.imbalance_ms) for r in spread]
        sigma = sum(x * y for x, y in xs) / sum(x * x for x, _ in xs) if xs else 0.0
        io_a, io_b = line_fit([r.p for r in runs], [r.io_ms for r in runs])
        steps = sum(r.steps for r in runs)
        phi = sum(r.resamplings for r in runs) / steps if steps else 0.0
        moved = [(n * (1 - 1 / r.p), r.bytes_per_resampling)
                 for r in (transfers or bench).runs.values() if r.p > 1 and r.resamplings]
        beta = sum(x * y for x, y in moved) / sum(x * x for x, _ in moved) if moved else 0.0
        measured = [r for r in runs if not math.isnan(r.task_cpu_ms + r.other_cpu_ms)]
        rest_a, rest_b = line_fit([r.p for r in measured],
                                  [r.task_cpu_ms + r.other_cpu_ms - c * n for r in measured])
        return ScalingModel(c, sigma, io_a, io_b, phi, beta, rest_a, rest_b)


def line_fit(xs: list[float], ys: list[float]) -> tuple[float, float]:
    if len(xs) < 2:
        return (ys[0] if ys else 0.0), 0.0
    mx, my = statistics.mean(xs), statistics.mean(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else 0.0
    return my - b * mx, b
