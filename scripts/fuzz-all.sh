#!/usr/bin/env bash
# Fuzzes every reader in turn: scripts/fuzz-all.sh SECONDS [WORKERS]
# (default 600 s on 2 workers: the runs that docs/reliability.md records). One summary line per
# target at the end; exits non-zero when any target had a finding.
set -euo pipefail
seconds=${1:-600}
export BUBBLES_FUZZ_WORKERS=${2:-2}
root=$(cd "$(dirname "$0")/.." && pwd)
failed=0
summary=()
for target in off ply obj stl vtk vtk_xml plot3d scene; do
  start=$(date +%s)
  status=0
  out=$(bash "$root/scripts/fuzz.sh" "$target" "$seconds" 2>&1) || status=$?
  echo "$out"
  total=$(grep -E '^#[0-9]+: cov:' <<<"$out" | tail -1 | sed -E 's/^#([0-9]+):.*/\1/')
  [[ -n $total ]] || total=$(grep -E '^stat::number_of_executed_units' <<<"$out" | awk '{print $2}')
  findings=$(grep -E '^findings:' <<<"$out" | awk '{print $2}')
  summary+=("$target: $(($(date +%s) - start)) s, ${total:-?} executions, ${findings:-?} findings, exit $status")
  if ((status != 0)); then failed=1; fi
done
printf '%s\n' "${summary[@]}"
exit $failed
