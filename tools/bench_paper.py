"""Tables, plots, the scaling model and report.md of `./stormslam bench paper` (tools/bench-paper.sh).

Reads what tools/bench-paper.sh measured in OUT/raw/ — JMH's CSV of FilterStepBenchmark
(Table 2), TopologyBenchmark's CSV in local mode (Figures 4–8) and the timings.csv of each
`map --cluster` run — and writes OUT/<name>.csv and OUT/<name>.png for table2, fig4, fig5a,
fig5b, fig5c, fig6, fig7, fig8 and model (tools/scaling_model.py), and OUT/report.md.

    .venv/bin/python tools/bench_paper.py OUT [--paper ../shared/docs/paper.md]
"""

from __future__ import annotations

import argparse
import csv
import math
import statistics
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from scaling_model import LocalBench, Run, ScalingModel  # noqa: E402

# Table 2 of the paper: serial ms per reading, (beams, cut-off) -> {particles: ms}
PAPER_TABLE2 = {
    (640, 0): {20: 987.8, 60: 2778.7, 100: 4633.84},
    (640, 140): {20: 792.86, 60: 2391.4, 100: 4008.7},
    (180, 0): {20: 180.0, 60: 537.0, 100: 927.2},
}
BEAMS = {"simbad": 640, "aces": 180}
# the paper's cluster: 5 worker nodes x 4 cores, one task per core, 1 Gbit Ethernet
PAPER_TASKS = (4, 8, 12, 16, 20)
PAPER_BANDWIDTH_BYTES_PER_MS = 1e9 / 8 / 1000


def number(text: str) -> float:
    return float(text) if text not in ("", None) else math.nan


def read_local(path: Path) -> LocalBench:
    rows = list(csv.DictReader(line for line in path.read_text().splitlines() if not line.startswith("#")))
    by_run = {r["run"]: r for r in rows}
    serial = by_run["serial"]
    runs = {}
    for r in rows:
        if not r["run"].startswith("p="):
            continue
        p = int(r["run"][2:])
        runs[p] = Run(p, int(r["steps"]), number(r["median_ms"]), number(r["compute_max_median_ms"]),
                      number(r["compute_mean_median_ms"]), number(r["io_median_ms"]),
                      number(r["imbalance_median_ms"]), number(r["gc_median_ms"]), int(r["resamplings"]),
                      number(r["bytes_per_resampling"]), number(r["evaluations_mean"]),
                      number(r["evaluations_sd"]), number(r.get("task_cpu_ms")),
                      number(r.get("other_cpu_ms")), number(r.get("jit_ms")), number(r["speedup_median"]))
    header = path.read_text().splitlines()[0]
    cpus = int(header.rsplit(";", 1)[1].split()[0]) if header.startswith("#") and header.endswith(" cores") else 0
    return LocalBench(number(serial["median_ms"]),
                      (number(serial["evaluations_mean"]), number(serial["evaluations_sd"])),
                      number(by_run["cpu-probe-2-threads"]["speedup_median"]), runs,
                      (number(serial.get("task_cpu_ms")), number(serial.get("other_cpu_ms"))), cpus)


def read_cluster(paths: list[Path], p: int, particles: int) -> Run:
    """The per-reading timings.csv of `map --cluster` runs (one per round), their readings pooled
    and summarised as TopologyBenchmark does."""
    rows = [r for path in paths for r in csv.DictReader(path.open()) if r["total_ms"] not in ("", None)]
    col = lambda name: [float(r[name]) for r in rows]  # noqa: E731
    resampled = [r for r in rows if float(r["resampled"]) == 1]
    evaluations = [e / particles for e in col("score_evaluations")]
    return Run(p, len(rows) // len(paths), statistics.median(col("total_ms")),
               statistics.median(col("compute_max_ms")),
               statistics.median(col("compute_mean_ms")), statistics.median(col("io_ms")),
               statistics.median(col("imbalance_ms")), statistics.median(col("gc_ms")),
               len(resampled) // len(paths),
               statistics.mean(float(r["bytes_moved"]) for r in resampled) if resampled else 0.0,
               statistics.mean(evaluations), statistics.stdev(evaluations) if len(evaluations) > 1 else 0.0)


def median_ms(timings: Path) -> float:
    """The median time of a run's processed readings (a gated reading's row has no total_ms)."""
    return statistics.median(float(r["total_ms"]) for r in csv.DictReader(timings.open()) if r["total_ms"])


@dataclass
class ClusterBench:
    """The cluster's rounds: the serial core beside it, the runs per p (readings pooled over the
    rounds) and each p's speed-up, the median of its rounds' (each over its round's serial run);
    probe: the median of the rounds' two-thread probes (NaN where none was taken)."""

    serial_ms: float
    probe: float
    runs: dict[int, Run]
    speedups: dict[int, float]


def read_cluster_rounds(raw: Path, particles: int, local: LocalBench) -> ClusterBench:
    rounds = sorted({int(d.name.split("-")[1][1:]) for d in raw.glob("cluster-r*-p*")})
    if rounds:
        named = [(f"cluster-r{k}-serial", f"cluster-r{k}-p", raw / f"cluster-r{k}-probe.csv") for k in rounds]
    else:  # the older layout: one round, no probe of its own (and before that, no serial run either)
        named = [("cluster-serial", "cluster-p", None)]
    serials, probes, by_p, ratios = [], [], {}, {}
    for serial_name, prefix, probe in named:
        beside = raw / serial_name / "timings.csv"
        serial = median_ms(beside) if beside.exists() else local.serial_ms
        serials.append(serial)
        if probe is not None and probe.exists():
            probes.append(float(probe.read_text().strip().split(",")[1]))
        for d in raw.glob(prefix + "*"):
            if (d / "timings.csv").exists() and d.name[len(prefix):].isdigit():
                p = int(d.name[len(prefix):])
                by_p.setdefault(p, []).append(d / "timings.csv")
                ratios.setdefault(p, []).append(serial / median_ms(d / "timings.csv"))
    runs = {p: read_cluster(paths, p, particles) for p, paths in sorted(by_p.items())}
    return ClusterBench(statistics.median(serials), statistics.median(probes) if probes else math.nan,
                        runs, {p: statistics.median(v) for p, v in ratios.items()})


def read_jmh(path: Path) -> list[dict]:
    if not path.exists():
        return []
    return list(csv.DictReader(path.open()))


def write_csv(path: Path, header: list[str], rows: list[list]) -> None:
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for row in rows:
            w.writerow([f"{v:.2f}" if isinstance(v, float) else v for v in row])


def save(fig, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# --- the report ------------------------------------------------------------------------------


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--paper", type=Path, help="the paper's text (only to name it in the report)")
    args = ap.parse_args()
    out: Path = args.out
    raw = out / "raw"
    settings = dict(kv.split("=", 1) for kv in (raw / "settings.txt").read_text().split() if "=" in kv)
    n = int(settings["particles"])
    report: list[str] = []

    # Table 2
    jmh = read_jmh(raw / "table2.csv") + read_jmh(raw / "table2-cutoff.csv")
    t2 = []
    for r in jmh:
        beams, cutoff, particles = BEAMS[r["Param: dataset"]], int(r["Param: cutoff"]), int(r["Param: particles"])
        paper = PAPER_TABLE2.get((beams, cutoff), {}).get(particles, math.nan)
        ours = float(r["Score"])
        t2.append([beams, cutoff, particles, ours, float(r["Score Error (99.9%)"] or "nan"), paper, paper / ours])
    t2.sort()
    write_csv(out / "table2.csv", ["beams", "cutoff", "particles", "ms", "ms_error", "paper_ms", "paper_over_ours"], t2)
    fig, ax = plt.subplots(figsize=(6, 4))
    for (beams, cutoff) in sorted({(r[0], r[1]) for r in t2}):
        rows = [r for r in t2 if (r[0], r[1]) == (beams, cutoff)]
        label = f"{beams} beams" + (f", cut-off {cutoff}" if cutoff else "")
        line, = ax.plot([r[2] for r in rows], [r[3] for r in rows], "o-", label=f"stormslam, {label}")
        ax.plot([r[2] for r in rows], [r[5] for r in rows], "x--", color=line.get_color(), label=f"paper, {label}")
    ax.set(xlabel="particles", ylabel="ms per reading (serial)", yscale="log", title="Table 2: serial time per reading")
    ax.legend(fontsize=7)
    save(fig, out / "table2.png")

    local = read_local(raw / "local.csv")
    cutoff = read_local(raw / "local-cutoff.csv")
    resample = read_local(raw / "local-resample.csv")
    clusters = read_cluster_rounds(raw, n, local)
    cluster = clusters.runs
    cluster_serial_ms = clusters.serial_ms
    # the cluster's speed-ups over its own rounds' probe; the local series' where it took none
    cluster_probe = local.probe if math.isnan(clusters.probe) else clusters.probe

    # Figure 4: time and speed-up against p, local and on the cluster
    # speed-ups: the median of the rounds' own (TopologyBenchmark's speedup_median)
    f4 = [["local", r.p, r.median_ms, r.speedup, r.speedup / local.probe]
          for r in sorted(local.runs.values(), key=lambda r: r.p)]
    f4 += [["cluster", r.p, r.median_ms, clusters.speedups[r.p], clusters.speedups[r.p] / cluster_probe]
           for r in cluster.values()]
    write_csv(out / "fig4.csv", ["mode", "p", "median_ms", "speedup", "speedup_over_probe"],
              [["serial", 1, local.serial_ms, 1.0, ""], ["serial beside the cluster", 1, cluster_serial_ms, 1.0, ""]]
              + f4)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.6))
    for mode in ("local", "cluster"):
        rows = [r for r in f4 if r[0] == mode]
        if rows:
            a1.plot([r[1] for r in rows], [r[2] for r in rows], "o-", label=mode)
            a2.plot([r[1] for r in rows], [r[3] for r in rows], "o-", label=mode)
    a1.axhline(local.serial_ms, color="grey", ls=":", label="serial (local series)")
    a1.axhline(cluster_serial_ms, color="grey", ls="--", label="serial beside the cluster")
    a2.axhline(local.probe, color="grey", ls=":", label=f"2-thread probe {local.probe:.2f}")
    if cluster_probe != local.probe:
        a2.axhline(cluster_probe, color="grey", ls="--", label=f"probe beside the cluster {cluster_probe:.2f}")
    a1.set(xlabel="ScanMatcher tasks p", ylabel="ms per reading", title=f"Figure 4: Simbad 640 beams, {n} particles")
    a2.set(xlabel="ScanMatcher tasks p", ylabel="speed-up over serial", title="speed-up (2 cores: p > 2 oversubscribed)")
    a1.legend(fontsize=8)
    a2.legend(fontsize=8)
    save(fig, out / "fig4.png")

    def split_rows(mode, runs):
        return [[mode, r.p, r.median_ms, r.compute_max_ms, r.compute_mean_ms, r.io_ms, r.gc_ms, r.imbalance_ms,
                 r.evaluations_mean, r.evaluations_sd, r.resamplings, r.bytes_per_resampling]
                for r in sorted(runs.values(), key=lambda r: r.p)]

    split = split_rows("local", local.runs) + split_rows("cluster", cluster)
    header = ["mode", "p", "total_ms", "compute_max_ms", "compute_mean_ms", "io_ms", "gc_ms", "imbalance_ms",
              "evaluations_mean", "evaluations_sd", "resamplings", "bytes_per_resampling"]

    # Figure 5a: I/O, GC and compute, and in local mode where the CPU goes
    cpu_of = {("local", r.p): (r.task_cpu_ms, r.other_cpu_ms, r.jit_ms) for r in local.runs.values()}
    write_csv(out / "fig5a.csv", ["mode", "p", "total_ms", "compute_max_ms", "io_ms", "gc_ms", "task_cpu_ms",
                                  "other_cpu_ms", "jit_ms"],
              [[r[0], r[1], r[2], r[3], r[5], r[6], *cpu_of.get((r[0], r[1]), (math.nan,) * 3)] for r in split])
    cpu_rows = [[r.p, r.median_ms, r.task_cpu_ms, r.other_cpu_ms, r.jit_ms,
                 (r.task_cpu_ms + r.other_cpu_ms) / r.median_ms]
                for r in sorted(local.runs.values(), key=lambda r: r.p) if not math.isnan(r.task_cpu_ms)]
    fig, ax = plt.subplots(figsize=(7, 3.8))
    labels = [f"{r[0][0]}{r[1]}" for r in split]
    ax.bar(labels, [r[3] for r in split], label="compute (slowest task)")
    ax.bar(labels, [r[5] for r in split], bottom=[r[3] for r in split], label="I/O")
    ax.bar(labels, [r[6] for r in split], bottom=[r[3] + r[5] for r in split], label="GC (max over tasks)")
    ax.set(xlabel="l = local, c = cluster; p", ylabel="ms per reading (medians)", title="Figure 5a: I/O, GC and compute")
    ax.legend(fontsize=8)
    save(fig, out / "fig5a.png")

    # Figure 5b: imbalance against total
    write_csv(out / "fig5b.csv", ["mode", "p", "total_ms", "imbalance_ms"], [[r[0], r[1], r[2], r[7]] for r in split])
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for mode in ("local", "cluster"):
        rows = [r for r in split if r[0] == mode]
        if rows:
            ax.plot([r[1] for r in rows], [r[7] for r in rows], "o-", label=f"{mode}: imbalance (max − mean)")
            ax.plot([r[1] for r in rows], [r[2] for r in rows], "s--", label=f"{mode}: total")
    ax.set(xlabel="p", ylabel="ms per reading (medians)", yscale="log", title="Figure 5b: overhead of imbalance")
    ax.legend(fontsize=7)
    save(fig, out / "fig5b.png")

    # Figure 5c: score evaluations per particle and reading
    f5c = [["serial", 1, *local.serial_evaluations]] + [[r[0], r[1], r[8], r[9]] for r in split]
    write_csv(out / "fig5c.csv", ["mode", "p", "evaluations_mean", "evaluations_sd"], f5c)
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.errorbar([f"{r[0][0]}{r[1]}" for r in f5c], [r[2] for r in f5c], yerr=[r[3] for r in f5c], fmt="o", capsize=4)
    ax.set(xlabel="s = serial, l = local, c = cluster; p", ylabel="score() calls per particle and reading",
           title="Figure 5c: step count, mean ± sd over readings")
    save(fig, out / "fig5c.png")

    # Figures 6 and 7: the cut-off of 140
    f6 = []
    for p in sorted(cutoff.runs):
        without = local.runs.get(p)
        f6.append([p, without.median_ms if without else math.nan, cutoff.runs[p].median_ms,
                   local.serial_ms / without.median_ms if without else math.nan, cutoff.serial_ms / cutoff.runs[p].median_ms,
                   without.imbalance_ms if without else math.nan, cutoff.runs[p].imbalance_ms])
    write_csv(out / "fig6.csv", ["p", "median_ms", "median_ms_cutoff", "speedup", "speedup_cutoff"], [r[:5] for r in f6])
    write_csv(out / "fig7.csv", ["p", "imbalance_ms", "imbalance_ms_cutoff"], [[r[0], r[5], r[6]] for r in f6])
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.6))
    a1.plot([r[0] for r in f6], [r[1] for r in f6], "o-", label="no cut-off")
    a1.plot([r[0] for r in f6], [r[2] for r in f6], "s-", label="cut-off 140")
    a2.plot([r[0] for r in f6], [r[3] for r in f6], "o-", label="no cut-off")
    a2.plot([r[0] for r in f6], [r[4] for r in f6], "s-", label="cut-off 140 (its own serial)")
    a1.set(xlabel="p", ylabel="ms per reading", title="Figure 6: time after the cut-off")
    a2.set(xlabel="p", ylabel="speed-up", title="speed-up after the cut-off")
    a1.legend(fontsize=8)
    a2.legend(fontsize=8)
    save(fig, out / "fig6.png")
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.plot([r[0] for r in f6], [r[5] for r in f6], "o-", label="no cut-off")
    ax.plot([r[0] for r in f6], [r[6] for r in f6], "s-", label="cut-off 140")
    ax.set(xlabel="p", ylabel="imbalance ms (median)", title="Figure 7: imbalance after the cut-off")
    ax.legend(fontsize=8)
    save(fig, out / "fig7.png")

    # Figure 8: resampling at every step
    f8 = []
    for p in sorted(resample.runs):
        base = local.runs.get(p)
        rr = resample.runs[p]
        f8.append([p, base.median_ms if base else math.nan, rr.median_ms, rr.median_ms - (base.median_ms if base else math.nan),
                   rr.resamplings, rr.steps, rr.bytes_per_resampling])
    write_csv(out / "fig8.csv", ["p", "median_ms", "median_ms_resample_every_step", "overhead_ms", "resamplings",
                                 "steps", "bytes_per_resampling"], f8)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.6))
    a1.plot([r[0] for r in f8], [r[1] for r in f8], "o-", label="Neff threshold 0.5")
    a1.plot([r[0] for r in f8], [r[2] for r in f8], "s-", label="resample every step")
    a2.plot([r[0] for r in f8], [r[6] / 1e3 for r in f8], "s-")
    a1.set(xlabel="p", ylabel="ms per reading", title="Figure 8: resampling overhead")
    a2.set(xlabel="p", ylabel="KB of maps moved per resampling", title="bytes moved per resampling")
    a1.legend(fontsize=8)
    save(fig, out / "fig8.png")

    # the scaling model: fitted here, checked here, predicted for the paper's cluster
    # the CPUs the local series ran on (its CSV's first line), both modes' machine
    cpus = local.cpus or cores()
    model = ScalingModel.fit(local, n, cpus, transfers=resample)
    # the cluster's check takes what was measured there: its I/O per step (its tuples cross the
    # hosts' links, local mode's stay in one JVM) and the compute per particle of its minutes (this
    # VM's speed drifts: c scaled by the serial core run beside it over the local series' serial)
    cluster_model = model.with_io(cluster.values()) if cluster else model
    cluster_c = model.c * cluster_serial_ms / local.serial_ms
    check = []
    for mode, runs, m, c in (("local", local.runs, model, model.c), ("cluster", cluster, cluster_model, cluster_c)):
        for r in sorted(runs.values(), key=lambda r: r.p):
            predicted = m.predict(r.p, n, cpus, PAPER_BANDWIDTH_BYTES_PER_MS, c=c)
            check.append([mode, r.p, r.median_ms, predicted, 100 * (predicted - r.median_ms) / r.median_ms])
    paper_c = PAPER_TABLE2[(640, 0)][100] / 100
    paper_rows = []
    for p in PAPER_TASKS:
        t = model.predict(p, 100, p, PAPER_BANDWIDTH_BYTES_PER_MS, c=paper_c)
        paper_rows.append(["paper cluster (predicted)", p, t, PAPER_TABLE2[(640, 0)][100] / t])
    write_csv(out / "model.csv", ["mode", "p", "measured_ms", "predicted_ms", "error_percent"], check)
    write_csv(out / "model-paper.csv", ["mode", "p", "predicted_ms", "predicted_speedup"], paper_rows)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.6))
    for mode in ("local", "cluster"):
        rows = [r for r in check if r[0] == mode]
        if rows:
            a1.plot([r[1] for r in rows], [r[2] for r in rows], "o", label=f"{mode}: measured")
            a1.plot([r[1] for r in rows], [r[3] for r in rows], "x--", label=f"{mode}: model")
    a1.set(xlabel="p", ylabel="ms per reading", title="model against this machine")
    a1.legend(fontsize=7)
    a2.plot([r[1] for r in paper_rows], [r[3] for r in paper_rows], "o-", label="model, paper's cluster")
    a2.plot(PAPER_TASKS, PAPER_TASKS, ":", color="grey", label="ideal")
    a2.set(xlabel="tasks (one per core)", ylabel="speed-up", title="Simbad 640, 100 particles, 20 cores, 1 Gbit")
    a2.legend(fontsize=7)
    save(fig, out / "model.png")

    within = [abs(r[4]) <= 10 for r in check if r[0] == "local" and r[1] <= 4]
    busy = [r[5] for r in cpu_rows if r[0] >= 2]
    busy_text = f"{min(busy):.2f}–{max(busy):.2f}" if busy else "not measured"
    probe_text = (f"{local.probe:.2f} (the cluster's runs took none of their own)" if math.isnan(clusters.probe)
                  else f"{local.probe:.2f} in the local series, {cluster_probe:.2f} beside the cluster")
    rounds = int(settings.get("rounds", "1"))
    rounds_text = (f"Figures 4 and 5: {rounds} rounds of the serial core and each p in turn, in each mode; a "
                   "time is the median over the rounds' readings, a speed-up the median of the rounds' own."
                   if rounds > 1 else "Figures 4 and 5: one run of the serial core and each p, in each mode.")
    report += [
        "# The paper's evaluation, reproduced on this machine",
        "",
        f"`./stormslam bench paper{' --quick' if settings['quick'] == '1' else ''}`: Simbad (640 beams), "
        f"{n} particles, the first {settings['readings']} readings, every reading processed, the paper's "
        "config (`config/paper-simbad.yaml`, the reference's proposal) without the cut-off unless said; "
        "local mode = one LocalCluster with the embedded broker (TopologyBenchmark); cluster = "
        "`./stormslam map --cluster` on 2 simulated hosts (network namespaces), RabbitMQ. Times are medians "
        "per processed reading. The machine: "
        f"{cpu_name()}, {cores()} cores; two-thread probe {probe_text}. {rounds_text} The paper's "
        f"numbers come from {args.paper.name if args.paper else 'paper.md'}: only Table 2 is given as "
        "numbers; its Figures 4–8 are plots, so we set their text's statements beside ours.",
        "",
        "## Table 2: serial time per reading (ms)",
        "",
        "| beams | cut-off | particles | stormslam | paper | paper / ours |",
        "|---|---|---|---|---|---|",
        *[f"| {r[0]} | {r[1] or '–'} | {r[2]} | {r[3]:.1f}{'' if math.isnan(r[4]) else f' ± {r[4]:.1f}'} | "
          f"{r[5]:.1f} | {r[6]:.1f}× |" for r in t2],
        "",
        "## Figure 4: time and speed-up against the ScanMatcher tasks",
        "",
        f"Serial core: {local.serial_ms:.1f} ms per reading in the local series' JVM (local speed-ups are "
        f"over it), {cluster_serial_ms:.1f} ms run on its own beside the cluster (`map --serial --threads 1`; "
        "the cluster's speed-ups are over it).",
        "",
        "| mode | p | ms per reading | speed-up | speed-up / probe |",
        "|---|---|---|---|---|",
        *[f"| {r[0]} | {r[1]} | {r[2]:.1f} | {r[3]:.2f} | {r[4]:.2f} |" for r in f4],
        "",
        "Paper: speed-up grows with the tasks up to 20 (5 nodes × 4 cores), less than ideal; for ACES "
        "(180 beams) it flattens after 12 tasks. Here 2 cores bound every speed-up by the probe; p > 2 "
        "is oversubscribed and shows what the extra tasks cost.",
        "",
        "## Figures 5a, 5b, 5c: I/O, GC, compute, imbalance, step count",
        "",
        "| " + " | ".join(header) + " |",
        "|" + "---|" * len(header),
        *["| " + " | ".join(f"{v:.1f}" if isinstance(v, float) else str(v) for v in r) + " |" for r in split],
        f"| serial | 1 | {local.serial_ms:.1f} | | | | | | {local.serial_evaluations[0]:.1f} | {local.serial_evaluations[1]:.1f} | | |",
        "",
        *(["Where the CPU goes in local mode, per reading, while the tasks compute (TopologyBenchmark's "
           "`CpuSplit`: the ScanMatcher tasks' threads against all the rest of the JVM — the other bolts, "
           "Storm, the embedded broker and ZooKeeper, the test gateway, the JIT, the GC):",
           "",
           "| p | ms per reading | tasks' CPU ms | the rest's CPU ms | of it the JIT's compiling ms | cores busy (CPU ÷ median ms) |",
           "|---|---|---|---|---|---|",
           *[f"| {r[0]} | {r[1]:.1f} | {r[2]:.1f} | {r[3]:.1f} | {r[4]:.1f} | {r[5]:.2f} |" for r in cpu_rows],
           "",
           f"The serial core: {local.serial_cpu[0]:.1f} ms of its thread's CPU per reading, "
           f"{local.serial_cpu[1]:.1f} ms of the rest's.",
           ""] if cpu_rows else []),
        "Paper: a nearly constant I/O overhead per reading against p (5a), GC negligible on average; the "
        "imbalance overhead about constant while the total falls with p (5b); the step count's standard "
        "deviation is large, single particles take 2–3× the mean (5c).",
        "",
        "## Figures 6 and 7: the cut-off of 140 score evaluations",
        "",
        "| p | ms | ms with cut-off | speed-up | speed-up with cut-off | imbalance ms | imbalance ms with cut-off |",
        "|---|---|---|---|---|---|---|",
        *["| " + " | ".join(f"{v:.2f}" if isinstance(v, float) else str(v) for v in r) + " |" for r in f6],
        "",
        f"Serial with the cut-off: {cutoff.serial_ms:.1f} ms. Paper: the cut-off removes the large peaks "
        "but gives no large gain in speed-up or average time; the imbalance overhead shrinks (Figure 7).",
        "",
        "## Figure 8: resampling at every step",
        "",
        "| p | ms (Neff threshold) | ms (resample every step) | overhead ms | resamplings / steps | bytes per resampling |",
        "|---|---|---|---|---|---|",
        *[f"| {r[0]} | {r[1]:.1f} | {r[2]:.1f} | {r[3]:.1f} | {r[4]} / {r[5]} | {r[6]:.0f} |" for r in f8],
        "",
        "Paper: resampling at every step adds a large overhead through the I/O of redistributing the "
        "particles and their maps.",
        "",
        "## Scaling model",
        "",
        "Code: `ScalingModel` in `tools/scaling_model.py`:",
        "",
        *[line[4:] if line.startswith("    ") else line for line in ScalingModel.__doc__.splitlines()],
        "",
        f"Fitted here: c = {model.c:.2f} ms per particle, σ = {model.sigma:.2f} ms, io(p) = {model.io_a:.2f} "
        f"{'+' if model.io_b >= 0 else '−'} {abs(model.io_b):.2f}·p ms, φ = {model.phi:.2f} resamplings per step, β = {model.beta:.0f} bytes per moved "
        f"particle, r(p) = {model.rest_a:.1f} {'+' if model.rest_b >= 0 else '−'} {abs(model.rest_b):.1f}·p ms; "
        f"cores = this machine's {cpus} CPUs (the probe read {local.probe:.2f}; the p ≥ 2 runs' CPU ÷ time "
        f"{busy_text}).",
        "",
        "Check against this machine; the cluster's rows with the I/O measured there, "
        f"io(p) = {cluster_model.io_a:.2f} {'+' if cluster_model.io_b >= 0 else '−'} {abs(cluster_model.io_b):.2f}·p ms, "
        f"and c = {cluster_c:.2f} ms (the serial core beside the cluster took {cluster_serial_ms:.1f} ms, "
        f"the local series' {local.serial_ms:.1f}):",
        "",
        "| mode | p | measured ms | model ms | error |",
        "|---|---|---|---|---|",
        *[f"| {r[0]} | {r[1]} | {r[2]:.1f} | {r[3]:.1f} | {r[4]:+.1f}% |" for r in check],
        "",
        f"Within 10% at p = 1…4 in local mode: {sum(within)} of {len(within)}.",
        "",
        f"Prediction for the paper's cluster (5 nodes × 4 cores, 1 Gbit; c from its Table 2: "
        f"{paper_c:.1f} ms per particle, σ scaled with c, our io(p) and β):",
        "",
        "| tasks | predicted ms | predicted speed-up |",
        "|---|---|---|",
        *[f"| {r[1]} | {r[2]:.0f} | {r[3]:.1f} |" for r in paper_rows],
        "",
        "Paper (Figure 4, read from its text): below ideal at 20 tasks, the losses being the I/O and the "
        "imbalance — the two terms that grow in the model.",
        "",
    ]
    (out / "report.md").write_text("\n".join(report))
    print(f"bench paper: wrote {out / 'report.md'} and {len(list(out.glob('*.png')))} plots")


def cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


def cores() -> int:
    import os

    return os.cpu_count() or 0


if __name__ == "__main__":
    main()
