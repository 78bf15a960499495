#!/usr/bin/env bash
# Checks that cfmpc's includes follow its layers (docs/ARCHITECTURE.md). Every include directive of
# every file in include/cfmpc/<layer>/ and src/<layer>/ is resolved to a file the way the compiler
# finds it: a quoted one beside the including file, then in include/; an angled one in include/. A
# file so found in include/cfmpc/ or src/ must be of the includer's layer or one the layer may use,
# and one in a detail/ folder of the includer's layer only. An include naming cfmpc/ that finds no
# file, one through a macro and one into the tree outside those folders are violations too: none has
# a layer to check. Prints each as FILE:LINE: ..., FILE relative to ROOT, and exits 1 if there is
# one, 2 if ROOT is no cfmpc tree.
#
#   scripts/check-include-layers.sh [ROOT]        check the tree at ROOT (default: this checkout)
#   scripts/check-include-layers.sh --self-test   check that planted violations are caught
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

# Sets the variable named $2 to the layer of $1, a path relative to include/cfmpc or src: its first
# folder, or base for a top-level file. No subshell: it runs for every include.
layer_of() {
  case "$1" in
    */*) printf -v "$2" %s "${1%%/*}" ;;
    *) printf -v "$2" %s base ;;
  esac
}

# Prints FILE LINE KIND NAME, \034 between them, for each include directive of the files given, KIND
# q(uoted), a(ngled) or m(acro, NAME then the directive's text). One pass over all files, since a
# process per file or per line costs more than the check. What the preprocessor accepts is read
# here too: lines continued by a backslash, the %: digraph, comments around the #, #include_next
# and #import. Comments spanning lines are not tracked: a directive inside one is checked as well.
list_includes() {
  awk '
    BEGIN {
      space = "([ \t\f\v]|/[*]([^*]|[*]+[^*/])*[*]+/)*"
      directive = "^(.*[*]/)?" space "(#|%:)" space "(include_next|include|import)"
    }
    FNR == 1 { continued = 0 }
    {
      sub(/\r$/, "")
      if (!continued) { text = ""; start = FNR }
      text = text $0
      continued = sub(/\\$/, "", text)
      if (continued || !match(text, directive)) next
      rest = substr(text, RSTART + RLENGTH)
      if (rest ~ /^[A-Za-z0-9_]/) next
      match(rest, "^" space)
      rest = substr(rest, RLENGTH + 1)
      kind = "m"; name = text
      if (rest ~ /^"/) close_at = index(substr(rest, 2), "\"")
      else if (rest ~ /^</) close_at = index(substr(rest, 2), ">")
      else close_at = 0
      if (close_at > 0) { kind = rest ~ /^"/ ? "q" : "a"; name = substr(rest, 2, close_at - 1) }
      printf "%s\034%d\034%s\034%s\n", FILENAME, start, kind, name
    }' "$@"
}

# Sets the array named $1 to the lines that the command after it prints, in one read: read and
# mapfile take a pipe a byte per system call, which would be most of the check's time.
lines_of() {
  local -n lines_of_array=$1
  local IFS=$'\n' - lines_of_output
  set -f
  lines_of_output=$("${@:2}") || true
  lines_of_array=($lines_of_output)
}

tree_files() {
  find "$@" -type f | LC_ALL=C sort
}

check_tree() {
  local root headers sources failed=0 file relative layer i found target target_layer where
  local -a top=()
  # Canonical, as realpath gives the included files: a symbolic link in the way changes no layer.
  lines_of top realpath -e -- "$1" "$1/include/cfmpc" "$1/src" 2> /dev/null
  [ "${#top[@]}" -eq 3 ] || {
    echo "check-include-layers: no include/cfmpc and src under $1" >&2
    return 2
  }
  root=${top[0]} headers=${top[1]} sources=${top[2]}
  # Every file, whatever its name: any of them can be included.
  local -a files=()
  lines_of files tree_files "$headers" "$sources"
  [ "${#files[@]}" -gt 0 ] || { echo "check-include-layers: no sources under $root" >&2; return 2; }

  local -A layer_of_file=()
  for file in "${files[@]}"; do
    relative=${file#"$headers/"}
    [ "$relative" != "$file" ] || relative=${file#"$sources/"}
    layer_of "$relative" layer
    if [ -z "${allowed[$layer]+set}" ]; then
      echo "${file#"$root/"}: folder '$layer' is not a known layer (add it to scripts/check-include-layers.sh and docs/ARCHITECTURE.md)"
      failed=1
      continue
    fi
    layer_of_file[$file]=$layer
  done

  local -a records=() from=() line=() kind=() name=() resolved=() found_paths=() canonical=()
  local record separator=$'\034'
  lines_of records list_includes "${files[@]}"
  for record in "${records[@]}"; do
    file=${record%%"$separator"*}
    [ -n "${layer_of_file[$file]+set}" ] || continue
    record=${record#*"$separator"}
    line+=("${record%%"$separator"*}")
    record=${record#*"$separator"}
    kind+=("${record%%"$separator"*}")
    record=${record#*"$separator"}
    name+=("$record")
    from+=("$file")
    # The candidates in the compiler's order, tested as it opens them: "x/../y.hpp" needs x/.
    found=
    case "${kind[-1]}:$record" in
      m:*) ;;
      ?:/*) [ ! -f "$record" ] || found=$record ;;
      q:*)
        if [ -f "${file%/*}/$record" ]; then
          found=${file%/*}/$record
        elif [ -f "$root/include/$record" ]; then
          found=$root/include/$record
        fi ;;
      a:*) [ ! -f "$root/include/$record" ] || found=$root/include/$record ;;
    esac
    resolved+=("$found")
    [ -z "$found" ] || found_paths+=("$found")
  done
  # One realpath for all the includes found; -m, so that its output lines up with its arguments.
  [ "${#found_paths[@]}" -eq 0 ] || lines_of canonical realpath -m -- "${found_paths[@]}"

  local next=0
  for i in "${!from[@]}"; do
    where="${from[$i]#"$root/"}:${line[$i]}:"
    layer=${layer_of_file[${from[$i]}]}
    if [ "${kind[$i]}" = m ]; then
      echo "$where an include through a macro cannot be checked; name the header: ${name[$i]}"
      failed=1
      continue
    fi
    if [ -z "${resolved[$i]}" ]; then
      if [[ "/${name[$i]}" == */cfmpc/* ]]; then
        echo "$where \"${name[$i]}\" is no file of the tree"
        failed=1
      fi
      continue
    fi
    target=${canonical[$next]}
    next=$((next + 1))
    relative=${target#"$headers/"}
    [ "$relative" != "$target" ] || relative=${target#"$sources/"}
    if [ "$relative" = "$target" ]; then
      case "$target" in
        "$root"/*)
          echo "$where \"${name[$i]}\" is ${target#"$root/"}, outside include/cfmpc and src"
          failed=1 ;;
      esac
      continue
    fi
    layer_of "$relative" target_layer
    if [ "$target_layer" = "$layer" ]; then
      continue
    fi
    case "/$relative" in
      */detail/*)
        echo "$where $layer may not include \"${name[$i]}\": ${target#"$root/"} is in a detail/ folder, private to $target_layer"
        failed=1
        continue ;;
    esac
    case " ${allowed[$layer]} " in
      *" $target_layer "*) ;;
      *)
        echo "$where $layer may not include \"${name[$i]}\": ${target#"$root/"} is in $target_layer"
        failed=1 ;;
    esac
  done
  return "$failed"
}

if [ "${1:-}" = "--self-test" ]; then
  root=$(cd "$(dirname "$0")/.." && pwd)
  scratch=$(mktemp -d)
  trap 'rm -rf "$scratch"' EXIT
  cp -r "$root/include" "$root/src" "$scratch/"
  : > "$scratch/outside.hpp"
  report=$(check_tree "$scratch") && status=0 || status=$?
  [ "$status" -le 1 ] || { echo "self-test: the check fails on the unmodified tree" >&2; exit 1; }
  [ -z "$report" ] || echo "self-test: the unmodified tree has $(wc -l <<< "$report") violation(s) of its own"

  # FILE|TEXT|EXPECT: a new FILE holding TEXT (printf %b), EXPECT caught or accepted. Each case in a
  # file of its own and judged by the reports on that file, so that one check of the planted tree
  # judges them all, and the tree's own violations neither hide nor fake a catch.
  cases=(
    'include/cfmpc/sim/quoted.hpp|#include "cfmpc/mpc/controller.hpp"|caught'
    'include/cfmpc/sim/angled.hpp|#include <cfmpc/mpc/controller.hpp>|caught'
    'include/cfmpc/sim/relative.hpp|#include "../mpc/controller.hpp"|caught'
    'include/cfmpc/sim/dot_dot.hpp|#include "cfmpc/sim/../mpc/controller.hpp"|caught'
    'src/sim/relative_to_include.cpp|#include "../../include/cfmpc/mpc/controller.hpp"|caught'
    'src/sim/relative_to_source.cpp|#include "../mpc/controller.cpp"|caught'
    'include/cfmpc/sim/spaces.hpp|  #  include  <cfmpc/mpc/controller.hpp>|caught'
    'include/cfmpc/sim/tabs.hpp|#\tinclude\t"cfmpc/mpc/controller.hpp"|caught'
    'include/cfmpc/sim/include_next.hpp|#include_next <cfmpc/mpc/controller.hpp>|caught'
    'include/cfmpc/sim/import.hpp|#import "cfmpc/mpc/controller.hpp"|caught'
    'include/cfmpc/sim/digraph.hpp|%:include "cfmpc/mpc/controller.hpp"|caught'
    'include/cfmpc/sim/comments.hpp|/* a\n*/ #/**/include/**/"cfmpc/mpc/controller.hpp"|caught'
    'include/cfmpc/sim/continued.hpp|#inc\\\nlude \\\n"cfmpc/mpc/controller.hpp"|caught'
    'include/cfmpc/sim/macro.hpp|#define CFMPC_PLANTED "cfmpc/mpc/controller.hpp"\n#include CFMPC_PLANTED|caught'
    'include/cfmpc/sim/not_a_header.inc|#include "cfmpc/mpc/controller.hpp"|caught'
    'include/cfmpc/mpc/detail.hpp|#include "cfmpc/dynamics/detail/recursions.hpp"|caught'
    'src/ocp/detail.cpp|#include "../../include/cfmpc/solver/detail/backward_pass_kernels.hpp"|caught'
    'include/cfmpc/sim/dangling.hpp|#include "cfmpc/sim/no_such_file.hpp"|caught'
    'include/cfmpc/mpc/sim.hpp|#include "cfmpc/sim/simulator.hpp"|caught'
    'include/cfmpc/model/dynamics.hpp|#include "cfmpc/dynamics/rnea.hpp"|caught'
    'include/cfmpc/core/model.hpp|#include "cfmpc/model/model.hpp"|caught'
    'include/cfmpc/sim/outside_layers.hpp|#include "../../../outside.hpp"|caught'
    'include/cfmpc/unknown/layer.hpp|#pragma once|caught'
    'include/cfmpc/mpc/relative_allowed.hpp|#include "../dynamics/rnea.hpp"|accepted'
    'include/cfmpc/dynamics/own_detail.hpp|#include <cfmpc/dynamics/detail/recursions.hpp>|accepted'
    'include/cfmpc/sim/beside.hpp|#include "simulator.hpp"|accepted'
    'include/cfmpc/sim/commented.hpp|// #include "cfmpc/mpc/controller.hpp"|accepted'
    'include/cfmpc/sim/system.hpp|#include <Eigen/Core>\n#include "vector"|accepted'
  )
  for planted in "${cases[@]}"; do
    file=${planted%%|*}
    text=${planted#*|}
    [ ! -e "$scratch/$file" ] || { echo "self-test: $file exists already; rename the case" >&2; exit 1; }
    [ -d "$scratch/${file%/*}" ] || mkdir -p "$scratch/${file%/*}"
    printf '%b\n' "${text%|*}" > "$scratch/$file"
  done
  report=$(check_tree "$scratch") || true
  missed=0
  for planted in "${cases[@]}"; do
    file=${planted%%|*}
    text=${planted#*|}
    expect=${text##*|}
    case $'\n'"$report" in
      *$'\n'"$file":*) got=caught ;;
      *) got=accepted ;;
    esac
    if [ "$got" = "$expect" ]; then result=$got; else result="NOT $expect"; missed=1; fi
    printf 'self-test: %-12s %s: %s\n' "$result" "$file" "$(printf '%b' "${text%|*}" | tr '\n' ' ')"
  done
  [ "$missed" -eq 0 ] || { echo "self-test: the check misjudged a planted include" >&2; exit 1; }
  echo "self-test: every planted violation was caught, every planted permitted include accepted"
  exit 0
fi

root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
check_tree "$root" && status=0 || status=$?
[ "$status" -ne 0 ] || echo "check-include-layers: every include follows the layers"
exit "$status"
