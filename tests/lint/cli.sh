#!/bin/sh
# Program interface audit: every program the Makefile builds (PROGRAMS, read
# from `make print-programs`, so a new program is covered without editing this
# file) must answer
#   --help              exit 0, usage text on stdout
#   an unknown option   exit 2, a message on stderr naming the option
# (also followed by a value, and for the subcommands of steersim/steerplant).
# The subcommands of steersim, steerplant and steeropt too (steeropt's read from its --help).
# One line per program: PASS cli_<name> or FAIL cli_<name>: <what>.
progs=$(make --no-print-directory -s print-programs) || { echo "FAIL cli_programs: make print-programs failed"; exit 1; }
[ -n "$progs" ] || { echo "FAIL cli_programs: PROGRAMS is empty"; exit 1; }
out=$(mktemp) && err=$(mktemp) || exit 2
trap 'rm -f "$out" "$err"' EXIT
bad_opt=--no-such-option-ms

# check_help label cmd...: exit 0 and "usage" on stdout
check_help() {
  label=$1; shift
  timeout 20 "$@" > "$out" 2> "$err"; rc=$?
  [ "$rc" -eq 0 ] || { why="$why; '$label' exited $rc"; return; }
  grep -qi usage "$out" || why="$why; '$label' printed no usage text on stdout"
}
# check_unknown label cmd...: exit 2 and the option named on stderr
check_unknown() {
  label=$1; shift
  timeout 20 "$@" > "$out" 2> "$err"; rc=$?
  [ "$rc" -eq 2 ] || why="$why; '$label' exited $rc, expected 2"
  grep -q -- "$bad_opt" "$err" || why="$why; '$label' did not name $bad_opt on stderr: $(head -c 160 "$err" | tr '\n' ' ')"
}

for p in $progs; do
  name=$(basename "$p")
  why=
  if [ ! -x "$p" ]; then
    echo "FAIL cli_$name: $p not built (make programs)"
    continue
  fi
  case $name in
    steersim|steerplant) subs="turn dlc slc" ;;
    # steeropt's subcommands from its own usage (the lines under "commands:")
    steeropt) subs=$("$p" --help 2> /dev/null | awk '/^commands:/ { c = 1; next } c && /^  [a-z]/ { print $1 }') ;;
    *) subs= ;;
  esac
  check_help "$name --help" "$p" --help
  check_unknown "$name $bad_opt" "$p" "$bad_opt"
  if [ -z "$subs" ]; then
    check_unknown "$name $bad_opt 1" "$p" "$bad_opt" 1
  fi
  for s in $subs; do
    check_help "$name $s --help" "$p" "$s" --help
    check_unknown "$name $s $bad_opt" "$p" "$s" "$bad_opt"
    check_unknown "$name $s $bad_opt 1" "$p" "$s" "$bad_opt" 1
  done
  if [ -z "$why" ]; then echo "PASS cli_$name"; else echo "FAIL cli_$name:${why#;}"; fi
done
