#!/usr/bin/env bash
# Side-by-side benchmark: locstudio's particle filters (locstudio-batch
# localize) against MRPT's pf-localization on MRPT's simulated datasets.
# See bench/mrpt/README.md.
#
#   bench/mrpt/run.sh [OUT_DIR]        (default /tmp/locstudio-mrpt-bench)
#
# Environment (all optional):
#   RUNS=10                      runs per tool and mode (MRPT cannot be seeded;
#                                ours use seeds 1..RUNS)
#   DATASETS="simul range_030_bearing_015"
#   MODES="global tracking"
#   TOOLS="mrpt ours"            which side(s) to run
#   OURS_CONFIGS="amcl amcl_tuned amcl_tuned_1k"   our configurations (see ours_args below):
#                                amcl: MRPT's KLD settings, nav2's default models
#                                amcl_tuned: + projects/carmen/params.yaml
#                                  (likelihood_field_prob, alpha 0.05), and for
#                                  global starts random-particle recovery and a
#                                  wide sensor model
#                                amcl_tuned_1k: amcl_tuned with min_particles
#                                  1000, near the count MRPT's finer KLD bins
#                                  keep (median 1200-1400 in tracking)
#                                emcl2, mcl: fixed particle counts
#   OURS_MAP=simul_gt_map_mrpt_thresh.yaml   map_server map our filters use
#   OURS_SET="..."               extra `--set section.key=value` words for ours
#   FIXED_PARTICLES_GLOBAL=40000, FIXED_PARTICLES_TRACKING=1000
#                                particle count of the fixed-size filters
#                                (emcl2, mcl)
#   LOCSTUDIO_DATA_DIR           data root (default ../shared/data from the repo)
#   LOCSTUDIO_BATCH              locstudio-batch binary (default build/bin/)
set -euo pipefail

OUT=${1:-/tmp/locstudio-mrpt-bench}
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
REPO=$(cd "$HERE/../.." && pwd)
DATA_ROOT=$(realpath -m "${LOCSTUDIO_DATA_DIR:-$REPO/../shared/data}")
DATA=$DATA_ROOT/mrpt
BATCH=${LOCSTUDIO_BATCH:-$REPO/build/bin/locstudio-batch}
RUNS=${RUNS:-10}
DATASETS=${DATASETS:-"simul range_030_bearing_015"}
MODES=${MODES:-"global tracking"}
TOOLS=${TOOLS:-"mrpt ours"}
OURS_CONFIGS=${OURS_CONFIGS:-"amcl amcl_tuned amcl_tuned_1k"}
OURS_MAP=${OURS_MAP:-simul_gt_map_mrpt_thresh.yaml}
OURS_SET=${OURS_SET:-}
FIXED_PARTICLES_GLOBAL=${FIXED_PARTICLES_GLOBAL:-40000}
FIXED_PARTICLES_TRACKING=${FIXED_PARTICLES_TRACKING:-1000}
HELPER=(python3 "$HERE/bench_mrpt.py")
TIME=/usr/bin/time

MRPT_INI=/usr/share/mrpt/config_files/pf-localization/localization_demo.ini
MRPT_DATASETS=/usr/share/mrpt/datasets/graphslam-engine-demos/action_observations_map

log() { echo "mrpt-bench: $*" >&2; }

# --- 1. dependencies (optional bench: not part of scripts/install-deps.sh) ---
missing=()
for p in mrpt-apps mrpt-common time; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  log "installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
for f in "$BATCH" /usr/bin/pf-localization "$MRPT_INI" "$DATA/README.md" "$DATA/$OURS_MAP"; do
  [ -e "$f" ] || { log "missing $f"; exit 1; }
done

LOAD_START=$(uptime)
mkdir -p "$OUT/results" "$OUT/work"
OUT=$(cd "$OUT" && pwd)
RES=$OUT/results
WORK=$OUT/work
rm -f "$RES"/*.json

# --- 2. MRPT's map: the same PGM (255 x P(free)) as a .gridmap, with its
# probabilities kept (image2gridmap) rather than thresholded. ---
eval "$("${HELPER[@]}" map-info "$DATA/simul_gt_map.yaml")"
MRPT_MAP=$WORK/simul_gt_map.gridmap.gz
image2gridmap -w -i "$MAP_IMAGE" -r "$MAP_RES" --px "$MAP_PX" --py "$MAP_PY" \
  -o "$MRPT_MAP" >"$WORK/image2gridmap.txt" 2>&1

# Initial spread of a tracking start: locstudio's InitialPose covariance is
# sigma 0.25 m and 0.1 rad (Gaussian); MRPT's app only starts uniform in a
# box, so the box has the same standard deviation: half-width sqrt(3) sigma.
TRACK_HW_XY=$(python3 -c 'print("%.4f" % (3 ** 0.5 * 0.25))')
TRACK_HW_DEG=$(python3 -c 'import math; print("%.4f" % math.degrees(3 ** 0.5 * 0.1))')

# KLD settings of MRPT's shipped ini, applied to our AMCL as far as it has
# them (its bins are fixed at nav2's 0.5 m x 10 deg; MRPT's ini uses 0.1 m).
KLD_MIN=$(sed -n 's/^\s*KLD_minSampleSize\s*=\s*\([0-9]*\).*/\1/p' "$MRPT_INI")
KLD_MAX=$(sed -n 's/^\s*KLD_maxSampleSize\s*=\s*\([0-9]*\).*/\1/p' "$MRPT_INI")
KLD_EPS=$(sed -n 's/^\s*KLD_epsilon\s*=\s*\([0-9.]*\).*/\1/p' "$MRPT_INI")
KLD_DELTA=$(sed -n 's/^\s*KLD_delta\s*=\s*\([0-9.]*\).*/\1/p' "$MRPT_INI")
KLD_Z=$(python3 -c "from statistics import NormalDist; print('%.4f' % NormalDist().inv_cdf(1 - $KLD_DELTA))")
log "MRPT ini: KLD min $KLD_MIN max $KLD_MAX epsilon $KLD_EPS delta $KLD_DELTA (z $KLD_Z)"

# Prints "PIPELINE ARGS..." of one of our configurations. Every scan is a
# filter update, as in pf-localization.
ours_args() {
  local config=$1 mode=$2 n=$FIXED_PARTICLES_TRACKING
  [ "$mode" = global ] && n=$FIXED_PARTICLES_GLOBAL
  local amcl="--set amcl.update_min_d=0 --set amcl.update_min_a=0
    --set amcl.min_particles=$KLD_MIN --set amcl.max_particles=$KLD_MAX
    --set amcl.pf_err=$KLD_EPS --set amcl.pf_z=$KLD_Z"
  case $config in
    amcl) echo "amcl $amcl" ;;
    amcl_tuned | amcl_tuned_1k)
      local extra="--params $REPO/projects/carmen/params.yaml"
      [ "$config" = amcl_tuned_1k ] && extra="$extra --set amcl.min_particles=1000"
      if [ "$mode" = global ]; then
        extra="$extra --set amcl.recovery_alpha_slow=0.001 --set amcl.recovery_alpha_fast=0.1
          --set amcl.laser_sigma_hit=0.5 --set amcl.laser_z_hit=0.2 --set amcl.laser_z_rand=0.8"
      fi
      echo "amcl $amcl $extra" ;;
    emcl2) echo "emcl2 --set emcl2.update_min_d=0 --set emcl2.update_min_a=0 --set emcl2.num_particles=$n" ;;
    mcl) echo "mcl --set mcl.update_min_d=0 --set mcl.update_min_a=0 --set mcl.particles=$n" ;;
    *) log "unknown configuration $config"; exit 2 ;;
  esac
}

for ds in $DATASETS; do
  CLF=$DATA/${ds}_flaser.clf.gz
  GT=$DATA/$ds.rawlog.GT.txt
  RAWLOG=$MRPT_DATASETS/$ds.rawlog
  for f in "$CLF" "$GT" "$RAWLOG"; do [ -e "$f" ] || { log "missing $f"; exit 1; }; done
  D=$WORK/$ds
  mkdir -p "$D"
  "${HELPER[@]}" gt-tum "$GT" "$D/gt.tum"
  # The CARMEN export's FLASER poses are odometry (+ laser offset), which
  # locstudio-batch reads as the log's ground truth; the real ground truth
  # is the MRPT GT file, evaluated separately.
  (cd "$D" && rawlog-edit --list-timestamps -i "$RAWLOG" >/dev/null 2>&1 && mv out.txt stamps.txt)
  # Short rawlog (no filter step) to measure pf-localization's start-up CPU.
  rawlog-edit --cut --from-index 0 --to-index 1 -w -i "$RAWLOG" -o "$D/startup.rawlog" >/dev/null 2>&1
  read -r GX GY GYAW GYAW_DEG < <("${HELPER[@]}" first-pose "$GT")
  read -r MX MY _ MYAW_DEG < <("${HELPER[@]}" first-pose "$GT" --stamps "$D/stamps.txt")

  for mode in $MODES; do
    case $mode in
      global)
        OURS_INIT=global
        MRPT_INIT=(init_PDF_mode=0 "init_PDF_min_x=$MAP_XMIN" "init_PDF_max_x=$MAP_XMAX"
                   "init_PDF_min_y=$MAP_YMIN" "init_PDF_max_y=$MAP_YMAX"
                   init_PDF_min_yaw_deg=-180 init_PDF_max_yaw_deg=180) ;;
      tracking)
        OURS_INIT="$GX,$GY,$GYAW"
        MRPT_INIT=(init_PDF_mode=1
                   "init_PDF_min_x=$(python3 -c "print($MX-$TRACK_HW_XY)")"
                   "init_PDF_max_x=$(python3 -c "print($MX+$TRACK_HW_XY)")"
                   "init_PDF_min_y=$(python3 -c "print($MY-$TRACK_HW_XY)")"
                   "init_PDF_max_y=$(python3 -c "print($MY+$TRACK_HW_XY)")"
                   "init_PDF_min_yaw_deg=$(python3 -c "print($MYAW_DEG-$TRACK_HW_DEG)")"
                   "init_PDF_max_yaw_deg=$(python3 -c "print($MYAW_DEG+$TRACK_HW_DEG)")") ;;
      *) log "unknown mode $mode"; exit 2 ;;
    esac

    # --- MRPT ---
    M=$D/mrpt_$mode
    if [[ " $TOOLS " == *" mrpt "* ]]; then
    mkdir -p "$M"
    common=("map_file=$MRPT_MAP" 3DSceneFrequency=-1 SHOW_PROGRESS_3D_REAL_TIME=false
            experimentRepetitions=1 "ground_truth_path_file=$GT" "${MRPT_INIT[@]}")
    "${HELPER[@]}" ini "$MRPT_INI" "$M/startup.ini" "${common[@]}" \
      "rawlog_file=$D/startup.rawlog" "logOutput_dir=$M/startup/LOG"
    mkdir -p "$M/startup"
    $TIME -f "%U %S %e" -o "$M/startup/time.txt" pf-localization "$M/startup.ini" >"$M/startup/out.txt" 2>&1
    STARTUP_CPU=$(awk 'NF==3 {print $1+$2}' "$M/startup/time.txt" | tail -1)
    log "$ds $mode: pf-localization start-up (map, $KLD_MAX initial particles, no update) ${STARTUP_CPU}s CPU"
    for r in $(seq 1 "$RUNS"); do
      R=$M/run_$(printf %02d "$r")
      mkdir -p "$R"
      "${HELPER[@]}" ini "$MRPT_INI" "$R/pf.ini" "${common[@]}" \
        "rawlog_file=$RAWLOG" "logOutput_dir=$R/LOG"
      $TIME -f "%U %S %e" -o "$R/time.txt" pf-localization "$R/pf.ini" >"$R/out.txt" 2>&1 \
        || { log "pf-localization failed, see $R/out.txt"; continue; }
      L=$(ls -d "$R"/LOG_000_* | head -1)
      rm -rf "$L/particles" "$L/3D"
      gzip -f "$R/out.txt"
      "${HELPER[@]}" score-mrpt --gt "$GT" --stamps "$D/stamps.txt" --stdout <(zcat "$R/out.txt.gz") \
        --exec-times "$L/exec_times.txt" --startup-cpu "$STARTUP_CPU" --time "$R/time.txt" \
        --out "$RES/${ds}__${mode}__mrpt__$(printf %02d "$r").json"
      log "$ds $mode mrpt run $r: $(python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print('converged' if d['converged'] else 'LOST', round(d.get('rmse_m', float('nan')), 3), 'm,', round(d['process_cpu_s'], 2), 's CPU')" "$RES/${ds}__${mode}__mrpt__$(printf %02d "$r").json")"
    done
    fi

    # --- ours ---
    [[ " $TOOLS " == *" ours "* ]] || continue
    for config in $OURS_CONFIGS; do
      P=$D/${config}_$mode
      mkdir -p "$P"
      read -r -a ARGS <<<"$(ours_args "$config" "$mode" | tr '\n' ' ') $OURS_SET"
      pipe=${ARGS[0]}
      SETS=("${ARGS[@]:1}")
      echo "$BATCH localize $CLF --map $DATA/$OURS_MAP --pipeline $pipe --init $OURS_INIT ${SETS[*]} --seed N --out DIR" >"$P/command.txt"
      for r in $(seq 1 "$RUNS"); do
        R=$P/run_$(printf %02d "$r")
        $TIME -f "%U %S %e" -o "$R.time.txt" "$BATCH" localize "$CLF" --map "$DATA/$OURS_MAP" \
          --pipeline "$pipe" --init "$OURS_INIT" "${SETS[@]}" --seed "$r" --out "$R" \
          >"$R.log.txt" 2>&1 || { log "localize failed, see $R.log.txt"; continue; }
        "$BATCH" evaluate --gt "$D/gt.tum" --est "$R/trajectory.tum" --align none --out "$R/eval" >/dev/null 2>&1 || true
        "${HELPER[@]}" score-ours --gt "$GT" --traj "$R/trajectory.tum" --run "$R/run.json" \
          --diag "$R/diagnostics.csv" --time "$R.time.txt" --ate "$R/eval/metrics.json" \
          --out "$RES/${ds}__${mode}__${config}__$(printf %02d "$r").json"
      done
      log "$ds $mode $config: $RUNS runs done ($(cat "$P/command.txt"))"
    done
  done
done

# --- 3. table ---
{
  echo "# locstudio vs MRPT pf-localization"
  echo
  echo "- date: $(date -u '+%Y-%m-%d %H:%M UTC'); machine: $(nproc) cores"
  echo "- uptime at the start: $LOAD_START"
  echo "- uptime at the end: $(uptime)"
  echo "- MRPT: mrpt-apps $(dpkg-query -W -f='${Version}' mrpt-apps), ini $MRPT_INI (KLD $KLD_MIN..$KLD_MAX, eps $KLD_EPS, delta $KLD_DELTA), map $MRPT_MAP"
  echo "- ours: $BATCH, map $DATA/$OURS_MAP; commands:"
  for f in "$WORK"/*/*/command.txt; do
    case $f in */mrpt_*) continue ;; esac
    echo "  - \`$(basename "$(dirname "$f")")\`: \`$(cat "$f")\`"
  done
  echo "- runs per row: $RUNS; convergence: position error < 0.3 m and heading error < 10 deg from then on"
  echo "- CPU/update, filter: ours run.json cpu_s / updates; MRPT (user+sys - start-up run) / updates"
  echo
} >"$OUT/results.md"
"${HELPER[@]}" table "$RES" "$OUT/table.md"
cat "$OUT/table.md" >>"$OUT/results.md"
log "wrote $OUT/results.md"
