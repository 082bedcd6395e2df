#!/bin/bash
# Fuzz every file reader (tests/files/fuzz_{veh,tir,cfg,ckpt,nodecfg,nsga2ckpt,frontchecks,sweepruns,sweepcsv}.c) with clang's
# libFuzzer + ASan + UBSan for a bounded time each, starting from the committed
# corpus (tests/files/corpus/<reader>/).  New inputs go to a temporary
# directory, never into the repository.
#   MS_FUZZ_FILES_SECONDS   time budget per reader (default 6)
#   MS_FUZZ_FILES_READERS   which readers (default: all)
# Prints PASS / FAIL / SKIPPED fuzz_<reader> (tests/run_tests.sh protocol) and
# fuzz_<reader>_executions= / _coverage= lines.
set -u
secs=${MS_FUZZ_FILES_SECONDS:-6}
CLANG=${CLANG:-clang}
readers=${MS_FUZZ_FILES_READERS:-"veh tir cfg ckpt nodecfg nsga2ckpt frontchecks sweepruns sweepcsv"}
out=build/fuzz
mkdir -p "$out"
tmp=$(mktemp -d) || exit 2
trap 'rm -rf "$tmp"' EXIT

skip_all() { for r in $readers; do echo "SKIPPED fuzz_$r: $1"; done; exit 0; }
if ! command -v "$CLANG" >/dev/null 2>&1; then skip_all "$CLANG not installed (apt-get install clang)"; fi
printf '#include <stdint.h>\n#include <stddef.h>\nint LLVMFuzzerTestOneInput(const uint8_t *d, size_t n){(void)d;(void)n;return 0;}\n' > "$tmp/probe.c"
if ! "$CLANG" -fsanitize=fuzzer,address,undefined -o "$tmp/probe" "$tmp/probe.c" >"$tmp/probe.log" 2>&1; then
  skip_all "clang cannot link libFuzzer ($(head -c 200 "$tmp/probe.log" | tr '\n' ' ')); install libclang-rt-14-dev"
fi

# The readers and everything they may use (every source of sim/ and core/),
# compiled once with the fuzzer's instrumentation into an archive: the link
# takes what each target needs, whatever files the readers come to use.
CF="-std=c11 -D_POSIX_C_SOURCE=200809L -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -Wall -Werror -Icore/steer -Icore/can -Icore/model -Ihal -Isim -Itests -Itests/files"
objs=""
for s in sim/*.c core/steer/*.c core/can/*.c core/model/*.c; do
  o="$tmp/$(echo "$s" | tr '/' '_' | sed 's/\.c$//').o"
  if ! nice "$CLANG" $CF -fsanitize=fuzzer-no-link -c "$s" -o "$o" >"$tmp/build.log" 2>&1; then
    for r in $readers; do echo "FAIL fuzz_$r: build of $s failed: $(head -c 400 "$tmp/build.log" | tr '\n' ' ')"; done
    exit 1
  fi
  objs="$objs $o"
done
ar rcs "$tmp/libfuzzsim.a" $objs

status=0
for r in $readers; do
  name=fuzz_$r
  if ! nice "$CLANG" $CF -DMS_LIBFUZZER -fsanitize=fuzzer "tests/files/fuzz_$r.c" "$tmp/libfuzzsim.a" -lm -lpthread \
       -o "$out/$name" >"$tmp/build.log" 2>&1; then
    echo "FAIL $name: build failed: $(head -c 400 "$tmp/build.log" | tr '\n' ' ')"; status=1; continue
  fi
  mkdir -p "$tmp/new_$r"
  (cd "$tmp" && mkdir -p "art_$r")
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 nice "$out/$name" -max_total_time="$secs" -timeout=10 \
    -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$tmp/art_$r/" \
    "$tmp/new_$r" "tests/files/corpus/$r" >"$tmp/run_$r.log" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$tmp/run_$r.log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$tmp/run_$r.log" | tail -1 | awk '{print $2}')
  if [ "$rc" -ne 0 ]; then
    echo "FAIL $name: libFuzzer exited $rc; last lines:"
    tail -30 "$tmp/run_$r.log"
    for a in "$tmp/art_$r"/*; do
      [ -e "$a" ] && cp "$a" "$out/${name}_$(basename "$a")" && echo "reproducer kept in $out/${name}_$(basename "$a")"
    done
    status=1; continue
  fi
  echo "${name}_seconds=$secs"
  echo "${name}_executions=${execs:-unknown}"
  echo "${name}_coverage=${cov:-unknown}"
  echo "PASS $name: ${execs:-?} inputs in ${secs} s, no crash, no sanitizer report"
done
exit $status
