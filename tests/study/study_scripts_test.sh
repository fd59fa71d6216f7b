#!/usr/bin/env bash
# The study examples on a small study of the static corridor (3 points x 2
# seeds): four GNU parallel shards merged hold the same results as one
# --jobs 2 run; the Slurm array's dry run prints, per task, the command it
# would run, and those commands run and merged give the same again; a study
# killed (SIGKILL) midway and started again runs only the missing runs.
#   study_scripts_test.sh LOCSTUDIO_BATCH SOURCE_DIR
set -euo pipefail
batch=$1 root=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cat > "$tmp/project.yaml" <<YAML
schema_version: 1
name: small
input:
  simulate: $root/projects/static-corridor/scenario.yaml
  set: [scenario.duration=4, lidar.beams=90, camera.enabled=false]
map: {build: ground_truth}
ground_truth_points: {every: 2}
pipelines:
  - {name: amcl, pipeline: amcl, seed: 3, params: {amcl: {max_particles: 200, min_particles: 100}}}
YAML
cat > "$tmp/study.yaml" <<YAML
schema_version: 1
name: scripts
project: project.yaml
pipelines: [amcl]
parameters:
  amcl.laser_z_hit: {range: [0.5, 0.95], steps: 3}
seeds: [1, 2]
objectives: [{metric: ate}, {metric: cpu_per_update}]
YAML

echo "== one run, --jobs 2"
"$batch" study "$tmp/study.yaml" --out "$tmp/single" --jobs 2
[ "$(wc -l < "$tmp/single/rows.jsonl")" -eq 6 ] || fail "expected 6 rows"

echo "== GNU parallel, four shards"
LOCSTUDIO_BATCH="$batch" "$root/scripts/study-parallel.sh" "$tmp/study.yaml" "$tmp/par" 4 --jobs 2
"$batch" study compare "$tmp/single" "$tmp/par/merged" || fail "parallel shards differ from the single run"

echo "== Slurm job array, dry run"
for i in 1 2 3; do
  got=$(SLURM_ARRAY_TASK_ID=$i SLURM_ARRAY_TASK_COUNT=3 SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_MAX=3 \
        SLURM_CPUS_PER_TASK=2 LOCSTUDIO_DRY_RUN=1 LOCSTUDIO_BATCH="$batch" \
        bash "$root/scripts/study-slurm.sbatch" "$tmp/study.yaml" "$tmp/slurm")
  want="$(printf '%q ' "$batch" study "$tmp/study.yaml" --out "$tmp/slurm/shard-$i" --shard "$i/3" --jobs 2)"
  [ "$got" = "$want" ] || fail "task $i would run '$got', expected '$want'"
  eval "$got"
done
"$batch" study merge "$tmp/slurm/shard-1" "$tmp/slurm/shard-2" "$tmp/slurm/shard-3" --out "$tmp/slurm/merged"
"$batch" study compare "$tmp/single" "$tmp/slurm/merged" || fail "Slurm shards differ from the single run"
if SLURM_ARRAY_TASK_ID=2 LOCSTUDIO_DRY_RUN=1 bash "$root/scripts/study-slurm.sbatch" "$tmp/study.yaml" "$tmp/x" \
     2> /dev/null; then
  fail "a task outside a job array ran"
fi

echo "== killed midway, started again"
# The study renames study.yaml and manifest.json as it starts, and the
# manifest again after each run: the 4th rename comes after the 2nd run.
if LOCSTUDIO_KILL_AFTER_RENAME=4 "$batch" study "$tmp/study.yaml" --out "$tmp/killed" --jobs 1 > /dev/null 2>&1; then
  fail "the study was not killed"
fi
done_before=$(wc -l < "$tmp/killed/rows.jsonl")
[ "$done_before" -eq 2 ] || fail "the kill came at $done_before rows, expected 2"
out=$("$batch" study "$tmp/study.yaml" --out "$tmp/killed" --jobs 2)
echo "$out"
echo "$out" | grep -q "6 runs in this shard, 2 already done, 4 run now" \
  || fail "the resumed study did not run only the missing runs"
"$batch" study compare "$tmp/single" "$tmp/killed" || fail "the resumed study differs from the single run"

echo "== report"
"$batch" study report "$tmp/single" --out "$tmp/report"
[ -s "$tmp/report/index.html" ] && [ -s "$tmp/report/param_sets.yaml" ] || fail "no report"
echo "PASS"
