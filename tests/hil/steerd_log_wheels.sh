#!/bin/bash
# steerd_log_wheels.sh LOG - steerd's --log of sent wheel commands as lines
#   <n-th frame of this axle> <axle> <left rad> <right rad>
# with the raw bus integers scaled by 2^-22 rad and printed %.9g, the form the
# HIL test also makes from candump + DBC, so the two can be compared as text.
awk '{ ax = ""; l = ""; r = "";
       for (i = 1; i <= NF; i++) { split($i, kv, "=");
         if (kv[1] == "axle") ax = kv[2]; else if (kv[1] == "left_raw") l = kv[2]; else if (kv[1] == "right_raw") r = kv[2] }
       if (ax == "" || l == "" || r == "") { print "steerd_log_wheels: bad line " NR ": " $0 > "/dev/stderr"; exit 1 }
       n[ax]++; printf "%d %s %.9g %.9g\n", n[ax], ax, l * 2.384185791015625e-07, r * 2.384185791015625e-07 }' "$1"
