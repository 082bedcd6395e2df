#!/bin/bash
# build/steerd end to end without kernel CAN: options, errors, the in-memory
# bus mode (--can mem), the log, the summary and a clean stop on SIGTERM.
# Real SocketCAN runs are in the HIL tests (tests/hil/).
set -u
SD=${SD:-build/steerd}
tmp=$(mktemp -d) || exit 2
trap 'rm -rf "$tmp"' EXIT
pass() { echo "PASS steerd_$1"; }
fail() { echo "FAIL steerd_$1: $2"; }
kv() { sed -n "s/^$1=//p" "$2" | head -1; }

if [ ! -x "$SD" ]; then echo "FAIL steerd_built: $SD missing (make build/steerd)"; exit 1; fi

"$SD" --help > "$tmp/help" 2>&1; rc=$?
if [ $rc -eq 0 ] && grep -q -- '--can IFACE' "$tmp/help" && grep -q -- '--trigger' "$tmp/help"; then pass help
else fail help "rc=$rc"; fi

usage_case() { # name, expected text, args...
  n=$1; want=$2; shift 2
  "$SD" "$@" > "$tmp/u.out" 2> "$tmp/u.err"; rc=$?
  if [ $rc -eq 2 ] && grep -q -- "$want" "$tmp/u.err"; then pass "usage_$n"
  else fail "usage_$n" "rc=$rc, stderr: $(head -c 200 "$tmp/u.err")"; fi
}
usage_case period "--period-us: '999' is not an integer in \[1000, 1000000\]" --can mem --period-us 999
usage_case trigger "--trigger: 'sometimes'" --can mem --trigger sometimes
usage_case no_can "--can IFACE is required"
usage_case unknown "unknown option '--frobnicate'" --can mem --frobnicate 1

# An interface that cannot be opened: no AF_CAN in this kernel, or no such
# device where there is one.  Either way: a message naming it, exit 1.
timeout 20 "$SD" --can msnosuch0 --cycles 1 --no-rt > "$tmp/o" 2> "$tmp/e"; rc=$?
if [ $rc -eq 1 ] && grep -q "cannot open CAN interface 'msnosuch0'" "$tmp/e"; then pass open_error
else fail open_error "rc=$rc, stderr: $(head -c 300 "$tmp/e")"; fi

# Period mode on the in-memory bus: counts and the log.
"$SD" --can mem --cycles 50 --no-rt --period-us 2000 --log "$tmp/cmd.log" > "$tmp/p.out" 2> "$tmp/p.err"; rc=$?
steps=$(kv steps "$tmp/p.out"); dok=$(kv demand_ok "$tmp/p.out"); tx=$(kv tx_frames "$tmp/p.out")
hb=$(( (50 * 2000 + 99999) / 100000 ))
if [ $rc -eq 0 ] && [ "$steps" = 50 ] && [ "$dok" = 50 ] && [ "$(kv demand_wrong_crc "$tmp/p.out")" = 0 ] \
   && [ "$tx" -ge $((50 * 5 + 1)) ] && [ "$tx" -le $((50 * 5 + hb + 1)) ]; then pass period_mem
else fail period_mem "rc=$rc steps=$steps demand_ok=$dok tx_frames=$tx"; fi
for k in rx_frames tx_frames tx_failed demand_wrong_crc demand_repeated demand_lost_frames demand_wrong_sequence \
         demand_stale_events speed_wrong_crc overruns latency_median_us latency_p99_us latency_max_us rss_kb; do
  grep -q "^$k=" "$tmp/p.out" || { fail summary_keys "no $k= line"; k=; break; }
done
[ -n "$k" ] && pass summary_keys

# Log: one line per wheel command (4 axles x 50 steps); every frame's bytes
# carry the logged raw angles (bytes 2-4 little-endian, 24-bit signed).
lines=$(wc -l < "$tmp/cmd.log" 2>/dev/null || echo 0)
bad=0
while read -r line; do
  raw=$(echo "$line" | sed -n 's/.* left_raw=\(-\{0,1\}[0-9]*\) .*/\1/p')
  hex=$(echo "$line" | sed -n 's/.*frame=[0-9A-F]*#\([0-9A-F]*\)$/\1/p')
  v=$(( 16#${hex:8:2}${hex:6:2}${hex:4:2} )); [ $v -ge 8388608 ] && v=$((v - 16777216))
  [ "$v" = "$raw" ] || bad=$((bad + 1))
done < "$tmp/cmd.log"
if [ "$lines" = 200 ] && [ $bad -eq 0 ] && ! ls "$tmp"/cmd.log.tmp* > /dev/null 2>&1; then pass log
else fail log "lines=$lines (want 200), mismatching frames=$bad"; fi

# Lockstep mode: one step per demand frame, no watchdog steps while fed.
"$SD" --can mem --trigger rx --cycles 300 --no-rt > "$tmp/r.out" 2>&1; rc=$?
if [ $rc -eq 0 ] && [ "$(kv steps "$tmp/r.out")" = 300 ] && [ "$(kv demand_ok "$tmp/r.out")" = 300 ] \
   && [ "$(kv watchdog_steps "$tmp/r.out")" = 0 ]; then pass rx_mem
else fail rx_mem "rc=$rc $(grep -E '^(steps|demand_ok|watchdog_steps)=' "$tmp/r.out" | tr '\n' ' ')"; fi

# SIGTERM: clean stop, summary, log renamed into place.
"$SD" --can mem --no-rt --log "$tmp/t.log" > "$tmp/t.out" 2>&1 &
pid=$!
for _ in $(seq 50); do ls "$tmp"/t.log.tmp* > /dev/null 2>&1 && break; sleep 0.1; done
sleep 0.3
kill -TERM $pid; wait $pid; rc=$?
if [ $rc -eq 0 ] && [ "$(kv steps "$tmp/t.out")" -gt 0 ] 2>/dev/null && [ -s "$tmp/t.log" ] && ! ls "$tmp"/t.log.tmp* > /dev/null 2>&1; then
  pass sigterm
else fail sigterm "rc=$rc steps=$(kv steps "$tmp/t.out")"; fi

# Configuration files.
printf 'max_angles_mdeg = -27000,-13700,13700,27000, -23000,-8390,8390,23000\ndemand_timeout_us = 80000 # ms\n' > "$tmp/ok.cfg"
"$SD" --can mem --cycles 5 --no-rt --config "$tmp/ok.cfg" > "$tmp/c.out" 2>&1; rc=$?
if [ $rc -eq 0 ] && [ "$(kv steps "$tmp/c.out")" = 5 ]; then pass config_ok; else fail config_ok "rc=$rc"; fi
printf '# comment\nspeed_timeout_us = 50000\nmax_detla = 3\n' > "$tmp/bad.cfg"
usage_case config_key "bad.cfg:3: max_detla: unknown key" --can mem --config "$tmp/bad.cfg"
printf 'max_delta = 16\n' > "$tmp/bad2.cfg"
usage_case config_range "bad2.cfg:1: max_delta: '16' is not an integer in \[1, 15\]" --can mem --config "$tmp/bad2.cfg"
printf 'max_angles_mdeg = -27000,-13700,13700,27000\n' > "$tmp/bad3.cfg"
usage_case config_count "4 values given, 8 expected" --can mem --config "$tmp/bad3.cfg"
printf 'max_angles_mdeg = -85000,-13700,13700,27000, -23000,-8390,8390,23000\n' > "$tmp/bad4.cfg"
usage_case config_mech "axle\[0\].max_inner_rad: .*85.000 deg" --can mem --config "$tmp/bad4.cfg"

# The same loop under ASan + UBSan, when `make test` has built that variant.
A=build/asan/steerd
if [ -x "$A" ] && [ "$SD" != "$A" ]; then
  ASAN_OPTIONS=detect_leaks=1 "$A" --can mem --trigger rx --cycles 300 --no-rt > "$tmp/a1" 2>&1; r1=$?
  ASAN_OPTIONS=detect_leaks=1 "$A" --can mem --cycles 20 --period-us 1000 --no-rt --log "$tmp/a.log" > "$tmp/a2" 2>&1; r2=$?
  if [ $r1 -eq 0 ] && [ $r2 -eq 0 ] && [ "$(kv steps "$tmp/a1")" = 300 ]; then pass asan_run
  else fail asan_run "rc=$r1/$r2: $(grep -m3 -E 'ERROR|runtime error' "$tmp/a1" "$tmp/a2")"; fi
else
  echo "SKIPPED steerd_asan_run: $A not built (make test builds it)"
fi
exit 0
