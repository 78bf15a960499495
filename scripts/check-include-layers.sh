#!/usr/bin/env bash
# Checks that cfmpc's includes follow its layers (docs/ARCHITECTURE.md): every `#include "cfmpc/..."`
# in include/cfmpc/<layer>/ and src/<layer>/ must name its own layer or one the layer may use, and
# a layer's detail/ headers only from the layer itself.
# Prints each violation as FILE:LINE: LAYER may not include TARGET, and exits 1 if there is one.
#
#   scripts/check-include-layers.sh [ROOT]        check the tree at ROOT (default: this checkout)
#   scripts/check-include-layers.sh --self-test   check that a planted violation is caught
set -euo pipefail

# What each layer may include besides itself. "base" is include/cfmpc/*.hpp (span.hpp), which every
# layer may use. A folder missing here is an error: a new layer must say where it stands.
declare -A allowed=(
  [base]=""
  [messages]="base"
  [spatial]="base"
  [model]="spatial base"
  [dynamics]="model spatial base"
  [core]="base"
  [solver]="core base"
  [ocp]="core dynamics model spatial messages base"
  [mpc]="ocp solver core dynamics model spatial messages base"
  [estimation]="dynamics model spatial messages base"
  [sim]="estimation dynamics model spatial messages base"
  [mujoco]="sim estimation dynamics model spatial messages base"
  [scenario]="mujoco sim estimation mpc ocp solver core dynamics model spatial messages base"
  [tools]="scenario mujoco sim estimation mpc ocp solver core dynamics model spatial messages base"
)

# The layer of a path relative to include/cfmpc or src: its first folder, or base for a top-level file.
layer_of() {
  case "$1" in
    */*) echo "${1%%/*}" ;;
    *) echo base ;;
  esac
}

check_tree() {
  local root=$1 failed=0 file relative layer line number target target_layer
  local -a files=()
  while IFS= read -r -d '' file; do files+=("$file"); done < <(
    find "$root/include/cfmpc" "$root/src" -type f \( -name '*.hpp' -o -name '*.cpp' -o -name '*.h' \) -print0 | sort -z)
  [ "${#files[@]}" -gt 0 ] || { echo "check-include-layers: no sources under $root" >&2; return 1; }
  for file in "${files[@]}"; do
    relative=${file#"$root/include/cfmpc/"}
    [ "$relative" != "$file" ] || relative=${file#"$root/src/"}
    layer=$(layer_of "$relative")
    if [ -z "${allowed[$layer]+set}" ]; then
      echo "$file: folder '$layer' is not a known layer (add it to scripts/check-include-layers.sh and docs/ARCHITECTURE.md)"
      failed=1
      continue
    fi
    while IFS=: read -r number line; do
      target=$(sed -E 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"cfmpc\/([^"]*)".*/\1/' <<< "$line")
      target_layer=$(layer_of "$target")
      [ "$target_layer" = "$layer" ] && continue
      # A layer's detail/ headers are its private kernels: no other layer includes them.
      case "$target" in
        */detail/*) echo "$file:$number: $layer may not include cfmpc/$target (private to $target_layer)"; failed=1; continue ;;
      esac
      case " ${allowed[$layer]} " in
        *" $target_layer "*) ;;
        *) echo "$file:$number: $layer may not include cfmpc/$target ($target_layer)"; failed=1 ;;
      esac
    done < <(grep -nE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"cfmpc/' "$file" || true)
  done
  return "$failed"
}

if [ "${1:-}" = "--self-test" ]; then
  root=$(cd "$(dirname "$0")/.." && pwd)
  scratch=$(mktemp -d)
  trap 'rm -rf "$scratch"' EXIT
  cp -r "$root/include" "$root/src" "$scratch/"
  check_tree "$scratch" > /dev/null || { echo "self-test: the unmodified tree already fails" >&2; exit 1; }
  # sim/ and mpc/ must never import each other; a lower layer never a higher one.
  for plant in "sim/simulator.hpp:cfmpc/mpc/controller.hpp" "mpc/controller.hpp:cfmpc/sim/simulator.hpp" \
               "model/model.hpp:cfmpc/dynamics/rnea.hpp" "core/action_model.hpp:cfmpc/model/model.hpp" \
               "ocp/node_state.hpp:cfmpc/dynamics/detail/recursions.hpp"; do
    cp "$root/include/cfmpc/${plant%%:*}" "$scratch/include/cfmpc/${plant%%:*}"
    printf '#include "%s"\n' "${plant##*:}" >> "$scratch/include/cfmpc/${plant%%:*}"
    if check_tree "$scratch" > /dev/null; then
      echo "self-test: a planted include of ${plant##*:} in ${plant%%:*} was not caught" >&2
      exit 1
    fi
    cp "$root/include/cfmpc/${plant%%:*}" "$scratch/include/cfmpc/${plant%%:*}"
  done
  echo "self-test: every planted violation was caught"
  exit 0
fi

root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
if check_tree "$root"; then
  echo "check-include-layers: every include follows the layers"
else
  exit 1
fi
