"""The scaling model of `bench paper` (tools/bench_paper.py): time per reading against the number
of ScanMatcher tasks, fitted to what TopologyBenchmark measures and used to predict other
machines (tools/test_scaling_model.py specifies it)."""

from __future__ import annotations

import dataclasses
import functools
import math
import statistics
from collections.abc import Iterable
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

        T(p) = max(c·N / p, (c·N + r(p)) / cores) + L(p) + io(p) + φ·B(p) / W

    c: compute per particle and reading (the p = 1 run's task compute / N); cores: the CPUs
    there are (here the machine's two, on the paper's cluster one per task: c·N and r(p) are
    CPU time, and the runs' CPU ÷ time shows both CPUs busy where the two-thread probe, a pure
    arithmetic loop whose two threads slow each other down, reads 1.5–1.9); r(p) = r_a +
    r_b·p: the CPU per reading beyond the particles' own — the other bolts, Storm's, the
    broker's and ZooKeeper's threads, the JIT, the GC, the tasks' tuple handling — which shares
    the cores with the tasks (fitted to the measured task and other CPU less c·N); so a task is
    never faster than its own particles' compute, and all the work of a reading must fit into
    the cores. L(p): what the tasks' unequal compute adds, each task the sum of N/p particle
    costs of standard deviation σ, so a task's cost has s = σ·sqrt(N/p). With a core per task
    (p ≤ cores) the step waits for the slowest: L = s·E[z₍₁₎], the expected largest of p
    standard normals. With more tasks than cores the scheduler shares the cores among the
    runnable tasks, so a core idles only once fewer tasks than cores are left: L = s·Σₖ
    (cores − k)·(E[z₍ₖ₎] − E[z₍ₖ₊₁₎]) / cores over k < cores (on two cores, half the gap
    between the two costliest tasks). σ is fitted to the imbalance measured with no more tasks
    than cores (beyond, the measured imbalance is the scheduler's time-slicing of the tasks,
    not the spread of the particles' costs). io(p) = a + b·p (fitted to the measured I/O per
    step); φ: resamplings per step; B(p) = β·N·(1 − 1/p): bytes of maps moved per resampling
    (a particle's copy lands on another task with probability 1 − 1/p; β fitted); W: bandwidth.
    """

    c: float
    sigma: float
    io_a: float
    io_b: float
    phi: float
    beta: float
    rest_a: float = 0.0
    rest_b: float = 0.0

    def predict(self, p: int, n: int, cores: int, bandwidth: float, c: float | None = None) -> float:
        c = self.c if c is None else c
        transfer = self.phi * self.beta * n * (1 - 1 / p) / bandwidth
        rest = max(0.0, self.rest_a + self.rest_b * p)  # a fitted line may cross zero
        compute = max(c * n / p, (c * n + rest) / cores)
        return compute + self.lead(p, n, cores, c) + self.io_a + self.io_b * p + transfer

    def lead(self, p: int, n: int, cores: int, c: float | None = None) -> float:
        """L(p): what the spread of the particles' costs adds to the step's compute."""
        # the spread of a particle's cost scales with its cost
        sigma = self.sigma * c / self.c if c is not None and self.c > 0 else self.sigma
        return sigma * math.sqrt(n / p) * spread_factor(p, cores)

    def with_io(self, runs: Iterable[Run]) -> "ScalingModel":
        """This model with io(p) fitted to other runs' I/O per step (e.g. a cluster's, whose tuples
        cross the hosts' links where local mode's stay in one JVM)."""
        runs = list(runs)
        io_a, io_b = line_fit([r.p for r in runs], [r.io_ms for r in runs])
        return dataclasses.replace(self, io_a=io_a, io_b=io_b)

    @staticmethod
    def fit(bench: LocalBench, n: int, cores: int, transfers: LocalBench | None = None) -> "ScalingModel":
        """Fitted to `bench`, measured on `cores` CPUs; β to the resamplings of `transfers` (e.g. a
        run that resamples at every step) when given, since a short run may not resample at all."""
        runs = sorted(bench.runs.values(), key=lambda r: r.p)
        # the compute of one task holding every particle: measured in the same run as the others
        c = (bench.runs[1].compute_mean_ms if 1 in bench.runs else bench.serial_ms) / n
        # σ: least squares of imbalance = σ·sqrt(N/p)·E[z₍₁₎] (the slowest task's lead over the
        # mean) over the runs with 1 < p ≤ the cores (beyond, the imbalance is the scheduler's
        # time-slicing of the tasks, not the spread of the particles' costs); over all p > 1 when
        # there is none
        spread = [r for r in runs if 1 < r.p <= cores] or [r for r in runs if r.p > 1]
        xs = [(math.sqrt(n / r.p) * normal_order_statistic(1, r.p), r.imbalance_ms) for r in spread]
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


def spread_factor(p: int, cores: int) -> float:
    """L(p) / s: the tasks' unequal costs in units of one task's standard deviation s (see
    ScalingModel): the largest's lead with a core each, the cores' expected idle share once
    fewer tasks than cores are left when the scheduler shares them."""
    if p <= cores:
        return normal_order_statistic(1, p)
    z = [normal_order_statistic(k, p) for k in range(1, cores + 1)]
    return sum((cores - k) * (z[k - 1] - z[k]) for k in range(1, cores)) / cores


@functools.cache
def normal_order_statistic(k: int, p: int) -> float:
    """E[z₍ₖ₎]: the expected k-th largest of p independent standard normals (trapezoidal rule
    over ±9 standard deviations, exact to about 1e-9 for the p here)."""
    if p == 1:
        return 0.0
    ways = math.comb(p, k) * k  # p! / ((k − 1)! (p − k)!)
    steps, lim = 4000, 9.0
    h = 2 * lim / steps
    total = 0.0
    for i in range(steps + 1):
        x = -lim + i * h
        below = 0.5 * (1 + math.erf(x / math.sqrt(2)))
        density = math.exp(-x * x / 2) / math.sqrt(2 * math.pi)
        total += (0.5 if i in (0, steps) else 1.0) * x * ways * below ** (p - k) * (1 - below) ** (k - 1) * density
    return total * h


def line_fit(xs: list[float], ys: list[float]) -> tuple[float, float]:
    if len(xs) < 2:
        return (ys[0] if ys else 0.0), 0.0
    mx, my = statistics.mean(xs), statistics.mean(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else 0.0
    return my - b * mx, b
