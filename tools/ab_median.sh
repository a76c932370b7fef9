#!/bin/bash
# Median throughput of several sph-bench binaries on one scene, the binaries
# alternating run by run so that the host's drift (+-10 % over minutes here)
# falls on all alike. Prints scene,threads,binary,median,min,max (p-steps/s).
# Usage: tools/ab_median.sh SCENE THREADS ROUNDS BIN_DIR...   (from the repository root)
set -euo pipefail
scene=$1; threads=$2; rounds=$3; shift 3
declare -A rates
for r in $(seq "$rounds"); do
  for b in "$@"; do
    rates[$b]+="$("$b/sph-bench" --one "$scene" --threads "$threads" | cut -d, -f7) "
  done
done
for b in "$@"; do
  python3 -c "import statistics as s; v=[float(x) for x in '${rates[$b]}'.split()]; print(f'$scene,$threads,$b,{s.median(v):.4e},{min(v):.4e},{max(v):.4e}')"
done
