#!/usr/bin/env bash
# Checks the size rule for engine/ and maps/: no function over 80 lines
# (clang-tidy's readability-function-size, LineThreshold 80), no source file
# over 500 lines. Prints every offender and exits 1 when there is one.
#
#   scripts/check-function-size.sh [-p BUILD_DIR] [FOLDER...]
#
# FOLDER: folders to check, relative to the repository root (default: every
# engine/* folder and maps). Their .cpp files are given to clang-tidy; their
# .h and .cpp files are held to the file limit. BUILD_DIR holds
# compile_commands.json (-DCMAKE_EXPORT_COMPILE_COMMANDS=ON); default
# $LOCSTUDIO_BUILD_DIR, else build/. CLANG_TIDY names the clang-tidy binary.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LOCSTUDIO_BUILD_DIR:-$root/build}"
readonly max_function_lines=80
readonly max_file_lines=500

usage() { sed -n '2,12p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }

folders=()
while (($# > 0)); do
  case "$1" in
    -p | --build-dir) build="${2:?$1 needs a folder}"; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    -*) echo "check-function-size: unknown option $1" >&2; usage >&2; exit 2 ;;
    *) folders+=("${1%/}"); shift ;;
  esac
done
if ((${#folders[@]} == 0)); then
  for d in "$root"/engine/*/; do folders+=("engine/$(basename "$d")"); done
  folders+=(maps)
fi

tidy="${CLANG_TIDY:-clang-tidy}"
command -v "$tidy" > /dev/null || { echo "check-function-size: $tidy not found" >&2; exit 2; }
build="$(cd "$build" 2> /dev/null && pwd)" || { echo "check-function-size: no build folder $build" >&2; exit 2; }
[[ -f "$build/compile_commands.json" ]] ||
  { echo "check-function-size: $build/compile_commands.json missing (configure with -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)" >&2; exit 2; }

sources=() files=()
for f in "${folders[@]}"; do
  [[ -d "$root/$f" ]] || { echo "check-function-size: no folder $f" >&2; exit 2; }
  while IFS= read -r -d '' file; do
    files+=("$file")
    [[ "$file" == *.cpp ]] && sources+=("$file")
  done < <(find "$root/$f" -maxdepth 1 -type f \( -name '*.cpp' -o -name '*.h' \) -print0 | sort -z)
done

offenders=0

# 1. Files over the line limit.
for file in "${files[@]}"; do
  lines=$(wc -l < "$file")
  if ((lines > max_file_lines)); then
    echo "${file#"$root"/}: $lines lines (limit $max_file_lines)"
    offenders=$((offenders + 1))
  fi
done

# 2. Functions over the line limit. Only our .cpp files are reported (no
# header filter); a file clang-tidy cannot parse is an error of the check.
# -Wno-error: clang's warnings that gcc does not give are not parse errors.
if ((${#sources[@]} > 0)); then
  log="$(mktemp)"
  trap 'rm -f "$log"' EXIT
  config="{CheckOptions: [{key: readability-function-size.LineThreshold, value: $max_function_lines}]}"
  status=0
  # One clang-tidy per few files, as many at once as there are cores, each
  # into its own log (so a warning and its note stay together).
  parts="$(mktemp -d)"
  trap 'rm -rf "$log" "$parts"' EXIT
  export tidy config build parts
  # shellcheck disable=SC2016  # expanded by the inner shell
  printf '%s\0' "${sources[@]}" |
    xargs -0 -n 4 -P "$(nproc)" sh -c '"$tidy" --quiet -checks="-*,readability-function-size" -config="$config" \
      --extra-arg=-Wno-error -p "$build" "$@" > "$(mktemp -p "$parts")" 2>&1' sh || status=$?
  cat "$parts"/* > "$log"
  # "file:line:col: warning: function 'F' exceeds recommended size/complexity
  # thresholds", then "note: N lines including whitespace and comments".
  while IFS= read -r report; do
    echo "${report#"$root"/}"
    offenders=$((offenders + 1))
  done < <(awk -v root="$root/" '
    / warning: function .* exceeds recommended size\/complexity/ {
      split($0, parts, ": warning: "); where = parts[1]
      match($0, /function \x27[^\x27]*\x27/); name = substr($0, RSTART + 9, RLENGTH - 9)
      next
    }
    where != "" && / note: [0-9]+ lines including whitespace/ {
      match($0, /[0-9]+ lines/); print where ": " name " " substr($0, RSTART, RLENGTH) " (limit '"$max_function_lines"')"
      where = ""
    }' "$log")
  if grep -q ': error: ' "$log"; then
    echo "check-function-size: clang-tidy could not check every file:" >&2
    grep ': error: ' "$log" >&2
    exit 2
  fi
  if ((status != 0)) && ((offenders == 0)); then
    echo "check-function-size: clang-tidy failed (exit $status):" >&2
    cat "$log" >&2
    exit 2
  fi
fi

if ((offenders > 0)); then
  echo "check-function-size: $offenders offender(s) in ${folders[*]}" >&2
  exit 1
fi
echo "check-function-size: ${#sources[@]} sources, ${#files[@]} files in ${folders[*]}: no function over $max_function_lines lines, no file over $max_file_lines lines"
