#!/bin/bash
# Private state of core/'s caller-owned structs (ms_steer, ms_node, ms_e2e_rx,
# ...): a struct field whose name ends in '_', declared in core/X/ms_foo.h, may
# be read or written only by core/X/ms_foo.c and ms_foo.h themselves.  Every
# other file of the tree (core, hal, sim, targets, tools, tests) must use the
# module's functions.  A test that must reach into the state (to provoke what
# validation forbids) marks the line "white-box".
# Prints PASS/FAIL lint_private, then lint_private_detects: the same check on a
# small tree with one violation must name it.
set -u
cd "$(dirname "$0")/../.." || exit 2

list_files() {
  if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then git ls-files -co --exclude-standard -- "$@"
  else find "$@" -type f 2> /dev/null; fi
}

# check_tree MIN: the check on the tree in the current directory.
check_tree() {
  local min=$1 why= h m names all=() n_names=0 f
  declare -A owner=()
  while IFS= read -r h; do
    m=${h%.h}
    # field declarations: "type name_;", "type name_[N];", "type a_, b_;" inside structs
    names=$(sed -n '/typedef struct\|^struct\|^typedef union/,/^}/p' "$h" | grep -v '^ *[/*]' |
            grep -oE '\b[a-z][a-z0-9_]*[a-z0-9]_\b *(\[[^]]*\])* *[;,]' | grep -oE '^[a-z][a-z0-9_]*_')
    for n in $names; do
      owner[$n]="${owner[$n]:-} $m"
      n_names=$((n_names + 1))
    done
  done < <(list_files core | grep -E '\.h$')
  [ "$n_names" -ge "$min" ] || why="$why; only $n_names private fields found in core/ headers"
  local pat
  pat=$(printf '%s\n' "${!owner[@]}" | sort -u | paste -sd'|')
  if [ -n "$pat" ]; then
    while IFS= read -r f; do
      local base=${f%.[ch]}
      while IFS=: read -r ln text; do
        case $text in *white-box*) case $f in tests/*) continue ;; esac ;; esac
        for n in $(echo "$text" | grep -oE "(\.|->)($pat)\b" | sed 's/^\.//; s/^->//' | sort -u); do
          local ok=0 o
          for o in ${owner[$n]}; do [ "$o" = "$base" ] && ok=1; done
          [ $ok -eq 1 ] || why="$why; $f:$ln uses private field $n of$(echo "${owner[$n]}" | sed 's| \([^ ]*\)| \1.h|g')"
        done
      done < <(grep -nE "(\.|->)($pat)\b" "$f")
    done < <(list_files core hal sim targets tools tests | grep -E '\.(c|h)$')
  fi
  if [ -z "$why" ]; then echo "PASS lint_private ($n_names private fields, used only by their own modules)"
  else echo "FAIL lint_private:${why#;}"; fi
}

check_tree 20

t=$(mktemp -d) || exit 2
trap 'rm -rf "$t"' EXIT
mkdir -p "$t/core/steer" "$t/sim"
printf 'typedef struct {\n    int level_;\n    int pub;\n} ms_thing;\n' > "$t/core/steer/ms_thing.h"
printf 'int get(ms_thing *t) { return t->level_; }\n' > "$t/core/steer/ms_thing.c"
printf 'int peek(ms_thing *t) { return t->level_ + t->pub; }\n' > "$t/sim/ms_user.c"
out=$(cd "$t" && check_tree 1)
if echo "$out" | grep -qF "sim/ms_user.c:1 uses private field level_ of core/steer/ms_thing.h" &&
   ! echo "$out" | grep -qF "ms_thing.c:"; then
  echo "PASS lint_private_detects"
else
  echo "FAIL lint_private_detects: got: $out"
fi
