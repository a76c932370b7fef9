#!/usr/bin/env bash
# Adds one paper case to the committed report without the other cases' runs
# (session 19: the runs of sessions 13-14 were lost with their machine).
# Runs the Makefile chain for CASE (sph-run resumes it if it is unfinished,
# then probes, spectra, figures and its kept inputs in reports/paper/data),
# draws the report over the kept inputs in a scratch folder and splices the
# case's rows and figures into reports/paper (tools/splice_report.py).
# Usage: tools/add_to_report.sh CASE [make variables, e.g. THREADS=2]
set -euo pipefail
cd "$(dirname "$0")/.."
case=${1:?usage: tools/add_to_report.sh CASE [VAR=value ...]}; shift
P=reports/paper
make "$@" $P/$case/pressure.svg $P/$case/pressure_spectra.svg $P/$case/snapshots.done $P/data/$case/stats.parquet
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cp -r $P/$case "$scratch/"
target/release/jump-chart report --runs $P/data --validation reports/validation/summary.csv -o "$scratch"
python3 tools/splice_report.py "$case" $P "$scratch"
