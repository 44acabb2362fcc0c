#!/usr/bin/env bash
# Coverage-guided fuzzing of everything that decodes untrusted bytes, for a time budget:
#   tools/fuzz.sh [SECONDS] [FILTER]        (also ./stormslam bench fuzz [SECONDS] [FILTER])
# Java: every @FuzzTest of slam-core and topology (Jazzer, JAZZER_FUZZ=1), one Maven run each,
# SECONDS (default 60) apiece, with a per-input timeout (the targets' @Timeout), a small heap (an
# allocation driven by a length field is an OutOfMemoryError, so a finding) and the coverage
# instrumentation on. Python: each of the gateway's Hypothesis properties (gateway/tests/
# test_fuzz_*.py) for SECONDS as well, under the "fuzz" profile, in rounds of
# STORMSLAM_FUZZ_EXAMPLES random examples (default 2000).
# FILTER keeps the Java targets whose name (Class.method) contains it; "python" keeps only the
# Python properties, "python:TEXT" those whose name contains TEXT. Prints one line per target — target,
# executions (Python: examples), findings — and exits 1 when there is any. A Java finding is
# written by Jazzer into the target's inputs folder (src/test/resources/<package>/<Class>Inputs/
# <method>/): fix the bug and keep the file, it becomes a regression input of the build.
# Logs: out/fuzz/<target>.log. The generated corpora stay in <module>/.cifuzz-corpus/ (ignored by
# git), so a later run goes on from there.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
SECONDS_EACH="${1:-60}"
FILTER="${2:-}"
if ! [[ "$SECONDS_EACH" =~ ^[1-9][0-9]*$ ]]; then
  echo "fuzz: SECONDS must be a positive whole number, got '$SECONDS_EACH'" >&2
  exit 2
fi
LOGS="$ROOT/out/fuzz"
mkdir -p "$LOGS"

# module class method, for every @FuzzTest method
targets() {
  local module file class
  for module in slam-core topology; do
    while IFS= read -r file; do
      class="$(sed -e "s|^$module/src/test/java/||" -e 's|\.java$||' -e 's|/|.|g' <<<"$file")"
      awk -v m="$module" -v c="$class" '
        /@FuzzTest/ { want = 1; next }
        want && match($0, /void [A-Za-z0-9_]+\(/) {
          print m, c, substr($0, RSTART + 5, RLENGTH - 6); want = 0 }' "$file"
    done < <(grep -rl --include='*FuzzTest.java' '@FuzzTest' "$module/src/test/java" | sort)
  done
}

inputs_dir() { # module class method -> the source folder Jazzer writes findings into
  local pkg="${2%.*}" simple="${2##*.}"
  echo "$1/src/test/resources/${pkg//.//}/${simple}Inputs/$3"
}

count_files() { find "$1" -maxdepth 1 -type f | wc -l; }

printf '%-62s %14s %9s\n' target executions findings
total_findings=0
failed_runs=0

if [[ "$FILTER" != python* ]]; then
  echo "fuzz: building slam-core and topology" >&2
  mvn -q -B -ntp -pl slam-core,topology -am -DskipTests install
fi

while read -r module class method; do
  name="${class##*.}.$method"
  [[ "$FILTER" != python* && ( -z "$FILTER" || "$name" == *"$FILTER"* ) ]] || continue
  dir="$(inputs_dir "$module" "$class" "$method")"
  mkdir -p "$dir"
  before="$(count_files "$dir")"
  log="$LOGS/$name.log"
  status=0
  JAZZER_FUZZ=1 JAZZER_MAX_DURATION="${SECONDS_EACH}s" \
    mvn -B -ntp -pl slam-core,topology -am test \
      -Dtest="$class#$method" -Dsurefire.failIfNoSpecifiedTests=false \
      -Djunit.jupiter.execution.timeout.mode=disabled -Djazzer.hooks=true \
      -DargLine=-Xmx768m >"$log" 2>&1 || status=$?
  runs="$(sed -n 's/^Done \([0-9]*\) runs in .*/\1/p' "$log" | tail -1)"
  findings=$(( $(count_files "$dir") - before ))
  if (( status != 0 && findings == 0 )); then
    findings="error"   # the run failed without writing an input: read the log
    failed_runs=$((failed_runs + 1))
  else
    total_findings=$((total_findings + findings))
  fi
  printf '%-62s %14s %9s\n' "java $module $name" "${runs:-?}" "$findings"
done < <(targets)

if [[ -z "$FILTER" || "$FILTER" == python* ]]; then
  tools/setup-python.sh
  # each property for SECONDS too: rounds of STORMSLAM_FUZZ_EXAMPLES random examples (a new
  # random start each round; Hypothesis keeps a failing example in gateway/.hypothesis/) until
  # the budget is spent or one fails
  properties="$(cd gateway && ../.venv/bin/python -m pytest -p no:cacheprovider --collect-only \
    tests/test_fuzz_*.py 2>/dev/null | grep '::')"
  for node in $properties; do
    name="${node##*::}"
    [[ "$FILTER" != python:* || "$name" == *"${FILTER#python:}"* ]] || continue
    log="$LOGS/python-$name.log"
    : >"$log"
    examples=0
    failed=0
    start=$SECONDS
    while (( SECONDS - start < SECONDS_EACH )); do
      status=0
      (cd gateway && HYPOTHESIS_PROFILE=fuzz \
        STORMSLAM_FUZZ_EXAMPLES="${STORMSLAM_FUZZ_EXAMPLES:-2000}" \
        ../.venv/bin/python -m pytest -q -p no:cacheprovider --hypothesis-show-statistics \
        "$node") >"$log.round" 2>&1 || status=$?
      ran="$(grep -Eo '[0-9]+ (passing|failing) examples' "$log.round" |
        awk '{n += $1} END {print n + 0}')"
      examples=$((examples + ran))
      cat "$log.round" >>"$log" && rm -f "$log.round"
      if (( status != 0 )); then
        if grep -q "^FAILED" "$log"; then failed=1; else failed_runs=$((failed_runs + 1)); fi
        break
      fi
    done
    total_findings=$((total_findings + failed))
    printf '%-62s %14s %9s\n' "python $name" "$examples" "$failed"
  done
fi

echo "fuzz: $total_findings finding(s), $failed_runs failed run(s); logs in out/fuzz/" >&2
(( total_findings == 0 && failed_runs == 0 ))
