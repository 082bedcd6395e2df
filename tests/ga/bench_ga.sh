#!/bin/bash
# GA benchmarks (make bench): evaluation throughput of the real steady turn at 1 and 2
# threads (median of 3 short runs each) and the wall time of one full Table 4.4 run 5.
SO=build/steeropt
T=$(mktemp -d /tmp/ms_bench_ga.XXXXXX) || exit 1
trap 'rm -rf "$T"' EXIT
median() { sort -g | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }
for th in 1 2; do
  for i in 1 2 3; do
    $SO turn --pop 20 --max-gen 4 --seed $i --threads $th --quiet --out "$T/b" | sed -n 's/^evals_per_s=//p'
  done | median > "$T/r$th"
done
r1=$(cat "$T/r1"); r2=$(cat "$T/r2")
echo "ga_evals_per_s_1t=$r1"
echo "ga_evals_per_s_2t=$r2"
awk -v a="$r1" -v b="$r2" 'BEGIN{if (a > 0) printf "ga_speedup_2t=%.2f\n", b / a}'
echo "ga_cores=$(nproc)"
$SO turn --run 5 --seed 1 --quiet --out "$T/run5" > "$T/run5.txt" || exit 1
echo "ga_run5_wall_s=$(sed -n 's/^wall_s=//p' "$T/run5.txt")"
echo "ga_run5_evaluations=$(sed -n 's/^evaluations=//p' "$T/run5.txt")"
echo "ga_run5_threads=$(sed -n 's/^threads=//p' "$T/run5.txt")"
