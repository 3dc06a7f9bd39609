# Shared helpers of the peer benchmarks (bench/run-support-peers, bench/run-curvy-peers).
# Source it after `cd` to the repository root:  . bench/lib.sh; bench_init
# Sets: peers (../shared/peers), shared (../shared/models), curvy (build/bin/curvy or $CURVY),
# work (a temporary directory removed on exit), runs (default 3; callers may change it).

bench_init() {
  peers=../shared/peers
  shared=../shared/models
  curvy=${CURVY:-build/bin/curvy}
  runs=${runs:-3}
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
}

# require TOOL... -> exits with a hint when one is missing
require() {
  local tool
  for tool in "$@"; do
    command -v "$tool" >/dev/null || {
      echo "bench: $tool not found (scripts/build; apt-get install prusa-slicer cura-engine cura time)" >&2
      exit 1
    }
  done
}

# median of the numbers on stdin
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }

# measure CMD... -> median wall seconds over $runs runs (/usr/bin/time), on stdout.
# If MEASURE_AFTER is set, it is eval'ed after each run with $run_index = 1..$runs
# (e.g. to keep each run's --stats file). Returns 1 (message on stderr) if a run fails.
measure() {
  : >"$work/times"
  local run_index
  for run_index in $(seq "$runs"); do
    /usr/bin/time -f "%e" -o "$work/t1" "$@" >/dev/null 2>&1 || {
      echo "bench: failed: $*" >&2
      return 1
    }
    cat "$work/t1" >>"$work/times"
    if [ -n "${MEASURE_AFTER:-}" ]; then eval "$MEASURE_AFTER"; fi
  done
  median <"$work/times"
}

# place_model MODEL:SCALE:UP -> sets $name and writes the placed mesh to $stl ($work/$name.stl):
# the same scaled, Z-up mesh on the bed for every tool.
place_model() {
  local file scale up
  IFS=: read -r file scale up <<<"$1"
  name=${file%.*}
  stl="$work/$name.stl"
  "$curvy" place "$shared/$file" -o "$stl" -q --set model.scale="$scale" --set model.up="$up"
}

# support_m FILE.gcode -> metres of filament in support types (any G-code flavour: M82/M83, G92)
support_m() {
  python3 - "$1" <<'PY'
import re, sys
absE, e, t, tot = True, 0.0, '', 0.0
for line in open(sys.argv[1]):
    if line.startswith(';TYPE:'): t = line[6:].strip(); continue
    c = line.split(';')[0]
    if c.startswith('M83'): absE = False
    elif c.startswith('M82'): absE = True
    elif c.startswith('G92'):
        m = re.search(r'E(-?[\d.]+)', c); e = float(m.group(1)) if m else e
    elif c.startswith(('G1', 'G0')):
        m = re.search(r'E(-?[\d.]+)', c)
        if not m: continue
        v = float(m.group(1)); d = v - e if absE else v
        e = v if absE else e + v
        # Only moves that go somewhere lay down material: an E-only move is a
        # retraction or its recovery (PrusaSlicer retracts on most support travels).
        if d > 0 and 'support' in t.lower() and re.search(r'[XY]-?[\d.]', c): tot += d
print(f"{tot / 1000:.3f}")
PY
}

# print_time_s FILE.gcode [FILE.gcode.log] -> the slicer's own print-time estimate, seconds.
# Curvy and PrusaSlicer: "; estimated printing time (normal mode) = 1d 2h 3m 4s" in the G-code;
# CuraEngine: "Print time (s): N" on its stderr (run-cura's OUT.gcode.log; its G-code header
# holds a placeholder). Empty if none is found.
print_time_s() {
  python3 - "$@" <<'PY'
import re, sys
units = {'d': 86400, 'h': 3600, 'm': 60, 's': 1}
for path in sys.argv[1:]:
    try:
        text = open(path, errors='replace').read()
    except OSError:
        continue
    m = re.search(r'^Print time \(s\): *(\d+)', text, re.M)
    if m: print(m.group(1)); break
    m = re.search(r'^; estimated printing time \(normal mode\) = (.*)$', text, re.M)
    if m:
        print(sum(int(n) * units[u] for n, u in re.findall(r'(\d+)([dhms])', m.group(1)))); break
PY
}
