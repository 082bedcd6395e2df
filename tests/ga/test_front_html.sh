#!/bin/bash
# The front's report page (steeropt front --html) in a real browser: Debian's chromium, headless.
# The page checks itself once loaded (sim/ms_front_html.h: every point drawn inside the plot, a
# table row and the plots of every point, every column sortable both ways, a point's plots opened,
# the marks drawn, no script error) and writes the result into <pre id="selfcheck">, which
# --dump-dom prints; a screenshot of the page with a point opened (#point-1) must not be blank.
# SKIPPED when chromium is not installed.  Run from the repo root.
SO=build/steeropt
T=$(mktemp -d /tmp/ms_front_html.XXXXXX) || exit 2
trap 'rm -rf "$T"' EXIT

if ! command -v chromium > /dev/null; then
  echo "SKIPPED front_html_selfcheck_chromium: chromium not installed (apt-get install chromium)"
  echo "SKIPPED front_html_screenshot_chromium: chromium not installed (apt-get install chromium)"
  exit 0
fi
[ -x "$SO" ] || { echo "FAIL front_html_built: $SO missing (make programs)"; exit 1; }

# two bias-sweep configurations to mark (sweep.csv's format; the figures are recomputed)
cat > "$T/sweep.csv" << 'EOF'
b1,radius_mm,max_slip_deg,fitness,dlc_cost_mm,dlc_passed,L1,L2,L3,L4,R1,R2,R3,R4
0.500,0,0,0,0,0,-29.4,-11.7,14.1,29.6,-20.6,-7.7,8.0,20.2
0.700,0,0,0,0,0,-29.0,-14.9,11.6,29.9,-24.3,-10.8,7.0,24.8
EOF
$SO front --pop 10 --max-gen 3 --seed 2 --dlc-budget 200 --sweep "$T/sweep.csv" --quiet --out "$T/f" \
  --html "$T/report.html" > "$T/f.txt" 2> "$T/f.err" || { echo "FAIL front_html_made: $(head -3 "$T/f.err")"; exit 1; }
n=$(grep '^front_points=' "$T/f.txt" | cut -d= -f2)

chrome() { # profile-less, offline headless chromium; args...
  local prof
  prof=$(mktemp -d)
  timeout 180 nice chromium --headless --no-sandbox --disable-gpu --disable-background-networking \
    --disable-component-update --disable-sync --no-first-run --user-data-dir="$prof" "$@"
  local rc=$?
  rm -rf "$prof"
  return $rc
}

chrome --virtual-time-budget=20000 --dump-dom "file://$T/report.html" > "$T/dom.html" 2> "$T/c1"
res=$(grep -o 'selfcheck result=[^<]*' "$T/dom.html" | head -1)
if echo "$res" | grep -q "^selfcheck result=ok points=$n drawn=$n rows=$n plots=$((2 * n)) " \
   && echo "$res" | grep -q ' marks=2 original=1 errors=0'; then
  pass_line="PASS front_html_selfcheck_chromium ($res)"
  echo "$pass_line"
else
  echo "FAIL front_html_selfcheck_chromium: '${res:-no selfcheck line in the DOM}' (want $n points): $(tail -2 "$T/c1" | tr '\n' ' ')"
fi

chrome --virtual-time-budget=20000 --window-size=1280,2200 --screenshot="$T/shot.png" "file://$T/report.html#point-1" \
  > "$T/c2" 2>&1
# a blank 1280x2200 page compresses to a few kB; the front, the table and the point's plots are far more
if [ -f "$T/shot.png" ] && [ "$(stat -c %s "$T/shot.png")" -gt 100000 ]; then
  echo "PASS front_html_screenshot_chromium ($(stat -c %s "$T/shot.png") bytes)"
else
  echo "FAIL front_html_screenshot_chromium: no or blank screenshot: $(tail -2 "$T/c2" | tr '\n' ' ')"
fi
if [ -n "${MS_FRONT_SHOT:-}" ] && [ -f "$T/shot.png" ]; then cp "$T/shot.png" "$MS_FRONT_SHOT"; fi
