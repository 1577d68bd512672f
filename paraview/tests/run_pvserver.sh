#!/usr/bin/env bash
# paraview.pvserver_np2: starts `mpirun -np 2 pvserver` on a free port, runs the parallel test
# script in `pvpython` as its client (the filter then runs in the server's two ranks), and stops
# the server whatever happens. Usage: run_pvserver.sh MPIEXEC PVSERVER PVPYTHON SCRIPT OUT.vtp
set -euo pipefail
mpiexec=$1 pvserver=$2 pvpython=$3 script=$4 out=$5
log=$(mktemp)
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
"$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$pvserver" --server-port="$port" \
  --force-offscreen-rendering >"$log" 2>&1 &
server=$!
cleanup() {
  kill "$server" 2>/dev/null || true
  wait "$server" 2>/dev/null || true
  rm -f "$log"
}
trap cleanup EXIT
for _ in $(seq 1 240); do
  grep -q "Accepting connection" "$log" && break
  if ! kill -0 "$server" 2>/dev/null; then
    echo "FAILED: pvserver exited before accepting a connection:" >&2
    cat "$log" >&2
    exit 1
  fi
  sleep 0.5
done
grep -q "Accepting connection" "$log" || { echo "FAILED: pvserver did not start in 120 s" >&2; cat "$log" >&2; exit 1; }
"$pvpython" --force-offscreen-rendering "$script" "$out" 2 "$port"
