#!/bin/bash
# Joins the shards of tools/slurm/study-array.sbatch and writes the OMPL logs,
# the Google Benchmark JSON and the report. Submit it to start when the array has succeeded:
#
#   array=$(sbatch --parsable tools/slurm/study-array.sbatch)
#   sbatch --dependency=afterok:$array tools/slurm/study-merge.sbatch
#
# Environment: NNCD_STUDY_OUT (default results/study), NNCD_RESULTS (default
# results: where the OMPL logs, radii.json, bench.json and the report are).
#SBATCH --job-name=nncd-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
out=${NNCD_STUDY_OUT:-results/study}
results=${NNCD_RESULTS:-results}
shopt -s nullglob
shards=("$out"/runs.shard-*-of-*.jsonl)
[ ${#shards[@]} -gt 0 ] || { echo "study-merge: no shard files in $out" >&2; exit 1; }
rm -rf "$results/ompl"
build/bin/nncd merge --out "$out/merged.jsonl" --ompl-log "$results/ompl" --gbench "$out/runs.gbench.json" \
  "${shards[@]}"
# The report, with the radii and benchmark sections when ci/study wrote their files.
extra=()
[ -f "$results/radii.json" ] && extra+=(--radii "$results/radii.json")
[ -f "$results/bench.json" ] && extra+=(--bench "$results/bench.json")
/usr/bin/python3 tools/report.py --runs "$out/merged.jsonl" "${extra[@]}" --out "$results" --nncd build/bin/nncd
