#!/bin/bash
# Interleaved before/after throughput of two sph-bench binaries: for every
# bench scene and 1 and 2 threads, the two binaries alternate, best of two
# runs each, so that the machine's drift (20-30 % over minutes here) falls
# on both alike. Prints scene,threads,before,after,gain.
# Usage: tools/ab_bench.sh OLD_SPH_BENCH NEW_SPH_BENCH   (from the repository root)
set -euo pipefail
old=$1; new=$2
for s in dam_break_5k dam_break_20k dam_break_80k dam_break_320k \
         T1_dx010_mixing_length T1_dx005_mixing_length T1_dx010_k_epsilon; do
  for t in 1 2; do
    o=0; n=0
    for r in 1 2; do
      a=$("$old" --one $s --threads $t | cut -d, -f7)
      b=$("$new" --one $s --threads $t | cut -d, -f7)
      o=$(python3 -c "print(max($o, $a))"); n=$(python3 -c "print(max($n, $b))")
    done
    python3 -c "print(f'$s,$t,{$o:.3e},{$n:.3e},{$n / $o:.2f}')"
  done
done
