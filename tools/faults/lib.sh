# What the fault drills share (sourced, with ROOT set): their arguments, the serial reference, the
# faulty run in the background, and the comparison that prints the fault table's row.
say() { echo "$(basename "$0" .sh): $*" >&2; }

# drill_args [INPUT [AT_S [FOR_S [OUT]]]]: the full ACES log (else data/aces_300.clf), the fault
# 40 s into the replay for 5 s, outputs in out/faults/<drill>; SEED from the environment (1)
drill_args() {
  INPUT="${1:-$ROOT/../shared/data/freiburg/aces.clf}"
  [[ -f "$INPUT" ]] || INPUT="$ROOT/data/aces_300.clf"
  AT="${2:-40}"
  FOR="${3:-5}"
  OUT="${4:-$ROOT/out/faults/$(basename "$0" .sh)}"
  SEED="${SEED:-1}"
}

# serial_reference: maps INPUT with --serial into $OUT/serial
serial_reference() {
  say "serial reference: $INPUT, seed $SEED"
  "$ROOT/stormslam" map "$INPUT" --serial --seed "$SEED" --out "$OUT/serial" --no-progress \
    >"$OUT/serial.log" 2>&1 || { say "the serial run failed ($OUT/serial.log)"; exit 1; }
}

# start_faulty_run ARGS...: the local topology into $OUT/fault, in the background (pid in $run);
# returns once the gateway replays
start_faulty_run() {
  "$ROOT/stormslam" map "$INPUT" --parallelism 2 --seed "$SEED" --out "$OUT/fault" --no-progress \
    "$@" >"$OUT/fault.log" 2>&1 &
  run=$!
  for _ in $(seq 900); do grep -q "replaying" "$OUT/fault.log" 2>/dev/null && break; sleep 0.2; done
}

# report FAULT INJECTED DOWN_AT UP_AT RC: prints what the logs say and the table row; exit status
# 0 when the run ended well and trajectory.tum and map.pgm equal the serial run's byte for byte
report() {
  python3 - "$OUT" "$@" <<'PY'
import json, re, sys, pathlib
out = pathlib.Path(sys.argv[1])
fault, injected, down, up, rc = sys.argv[2], sys.argv[3], float(sys.argv[4]), float(sys.argv[5]), int(sys.argv[6])
log = (out / "fault.log").read_text(errors="replace")
run = json.loads((out / "fault" / "run.json").read_text()) if (out / "fault" / "run.json").exists() else {}
same = {f: (out / "serial" / f).exists() and (out / "fault" / f).exists()
        and (out / "serial" / f).read_bytes() == (out / "fault" / f).read_bytes() for f in ("trajectory.tum", "map.pgm")}
# the first answer after the fault: the gateway's timings carry no wall clock, so the logs tell
events = {"topology back": re.findall(r"the broker is back after ([\d.]+) s", log),
          "gateway back": re.findall(r"reconnected to the broker after ([\d.]+) s", log),
          "answered again": re.findall(r"answered again ([\d.]+) s after the broker went", log),
          "gateway gone / back": re.findall(r"is (gone|back after \d+ ms)", log),
          "registered again": re.findall(r"registered (\S+) again", log),
          "steps given up": re.findall(r"step (\d+) given up", log)}
print(f"{fault}: down {up - down:.1f} s; " + "; ".join(f"{k}: {v}" for k, v in events.items() if v))
print(f"sent {run.get('sent')}, answered {run.get('answered')}, dropped {run.get('dropped')}, resent "
      f"{run.get('resent')}, reconnects {run.get('reconnects')}, reregistered {run.get('reregistered')}, "
      f"partial {run.get('partial')}, exit {rc}")
print(f"| {fault} | {injected} | see above | see above | {run.get('dropped', '?')} of {run.get('sent', '?')} | "
      f"trajectory.tum {'identical' if same['trajectory.tum'] else 'DIFFERENT'}, "
      f"map.pgm {'identical' if same['map.pgm'] else 'DIFFERENT'} |")
sys.exit(0 if all(same.values()) and rc == 0 and not run.get("partial") else 1)
PY
}
