# Which worker JVM of a topology on the pseudo-distributed cluster holds what (sourced by
# tools/faults.sh and tools/soak.sh). A worker JVM is the process whose first org.apache.storm.*
# argument is the main class org.apache.storm.daemon.worker.Worker (its log writer's command
# line names the class too, later); -Dstorm.id, -Dworker.port and -Dworkers.artifacts name its
# worker.log, where Storm lists the executors it loads.
WORKER_MAIN=org.apache.storm.daemon.worker.Worker

jvm_prop() { # PID NAME: the value of -DNAME=...
  tr '\0' '\n' <"/proc/$1/cmdline" 2>/dev/null | sed -n "s/^-D$2=//p" | head -1
}

# pid of each live worker JVM (never a log writer) of topology NAME
worker_jvms() { # NAME
  local pid first
  for pid in $(pgrep -f "$WORKER_MAIN" || true); do
    first="$(tr '\0' '\n' <"/proc/$pid/cmdline" 2>/dev/null | grep -m1 '^org\.apache\.storm\.' || true)"
    [[ "$first" == "$WORKER_MAIN" ]] || continue
    [[ "$(jvm_prop "$pid" storm.id)" == "$1"-* ]] && echo "$pid"
  done
  return 0
}

worker_log() { # PID
  echo "$(jvm_prop "$1" workers.artifacts)/$(jvm_prop "$1" storm.id)/$(jvm_prop "$1" worker.port)/worker.log"
}

components() { # WORKER_LOG: the components whose executors it loaded, one a line
  sed -n 's/.*Loading executor tasks \([A-Za-z]*\):.*/\1/p' "$1" | grep -v '^__' | sort -u
}

# the worker JVM to kill: WHICH (any | dispatcher | scanmatcher) of topology NAME, as
# "PID WORKER_LOG COMPONENT..."; 1 when there is none
pick_worker() { # NAME WHICH
  local pid log c
  for pid in $(worker_jvms "$1"); do
    log="$(worker_log "$pid")"
    [[ -f "$log" ]] || continue
    c="$(components "$log" | tr '\n' ' ')"
    case "$2" in
      any) ;;
      dispatcher) [[ " $c" == *" DispatcherBolt "* ]] || continue ;;
      scanmatcher) [[ " $c" == *" ScanMatcherBolt "* && " $c" != *" DispatcherBolt "* ]] || continue ;;
    esac
    echo "$pid $log $c"
    return 0
  done
  return 1
}
