#!/usr/bin/env python3
"""Where a JVM's CPU goes, by thread: every INTERVAL seconds, per group of threads with the same
name up to their numbers, the CPU they ran (ms per second), how long they waited to run (ms per
second on the run queue: a busy machine preempting them) and their voluntary / involuntary
context switches per second. Linux only (/proc/PID/task/*/schedstat and status); thread names
from `jcmd PID Thread.print` (the JDK's).

    tools/thread-cpu.py PID [INTERVAL [COUNT]]      (default 10 s, once)
"""
import os
import re
import subprocess
import sys
import time


def thread_names(pid: int) -> dict[int, str]:
    dump = subprocess.run(["jcmd", str(pid), "Thread.print"], capture_output=True, text=True).stdout
    names = {}
    for line in dump.splitlines():
        m = re.match(r'^"(.*?)".*\bnid=(0x[0-9a-f]+|\d+)', line)
        if m:
            names[int(m.group(2), 0)] = m.group(1)
    return names


def sample(pid: int) -> dict[int, tuple[int, int, int, int]]:
    """Per thread id: ns run, ns waited to run, voluntary and involuntary context switches."""
    out = {}
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            run, wait, _ = open(f"/proc/{pid}/task/{tid}/schedstat").read().split()
            status = open(f"/proc/{pid}/task/{tid}/status").read()
        except OSError:
            continue  # the thread ended
        switches = [int(re.search(rf"^{k}:\s+(\d+)", status, re.M).group(1))
                    for k in ("voluntary_ctxt_switches", "nonvoluntary_ctxt_switches")]
        out[int(tid)] = (int(run), int(wait), *switches)
    return out


def main() -> None:
    pid = int(sys.argv[1])
    # jcmd attaches by sending SIGQUIT, which kills a process that is not a JVM (a shell
    # wrapping one, say): refuse anything but a java binary
    if os.path.basename(os.readlink(f"/proc/{pid}/exe")) != "java":
        sys.exit(f"thread-cpu: process {pid} is not a JVM ({os.readlink(f'/proc/{pid}/exe')})")
    interval = float(sys.argv[2]) if len(sys.argv) > 2 else 10.0
    count = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    for _ in range(count):
        names, before = thread_names(pid), sample(pid)
        time.sleep(interval)
        after = sample(pid)
        groups: dict[str, list[float]] = {}
        for tid, now in after.items():
            then = before.get(tid, (0, 0, 0, 0))
            g = groups.setdefault(re.sub(r"\d+", "#", names.get(tid, "?"))[:60], [0, 0, 0, 0, 0])
            for k in range(4):
                g[k] += (now[k] - then[k]) / interval
            g[4] += 1
        total = sum(g[0] for g in groups.values()) / 1e9
        print(f"--- {time.strftime('%H:%M:%S')}: {total:.2f} cores")
        print(f"{'cpu ms/s':>9} {'wait ms/s':>9} {'vcs/s':>7} {'ivcs/s':>7} threads  name")
        for name, g in sorted(groups.items(), key=lambda kv: -kv[1][0])[:15]:
            print(f"{g[0] / 1e6:9.1f} {g[1] / 1e6:9.1f} {g[2]:7.0f} {g[3]:7.0f} {g[4]:7d}  {name}")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
