#!/bin/bash
# run_latency.sh PROBE OUTDIR "RATES" SECONDS DEVEL [FLAGS]: starts its own roscore on a free port, runs
# latency_probe at each rate without and with a debug_image subscriber, writes OUTDIR/r<rate>_<dbg>.json
# and OUTDIR/latency.md, stops the roscore (by its PID). FLAGS go to every probe run (--depth: the depth
# pipeline, make perf-latency-depth).
set -eo pipefail
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
probe=$1 out=$2 rates=$3 seconds=$4 devel=$5 flags=${6:-}
source "$devel/setup.bash"
mkdir -p "$out"
export ROS_HOME=${ROS_HOME:-$out/ros_home}
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("",0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$port
roscore -p "$port" > "$out/roscore.log" 2>&1 &
core=$!
trap 'kill -INT $core 2>/dev/null; wait $core 2>/dev/null || true' EXIT
for i in $(seq 50); do rosparam list > /dev/null 2>&1 && break; sleep 0.2; done
for rate in $rates; do
  for dbg in nodebug debug; do
    flag=; [ $dbg = debug ] && flag=--debug
    "$probe" --rate "$rate" --seconds "$seconds" $flag $flags --json "$out/r${rate}_${dbg}.json" | tee -a "$out/latency.log"
  done
done
/usr/bin/python3 - "$out" <<'PY'
import glob, json, os, sys
out = sys.argv[1]
rows = [json.load(open(p)) for p in glob.glob(os.path.join(out, 'r*_*.json'))]
rows.sort(key=lambda r: (r['debug'], r['rate']))
lines = ['| input rate [Hz] | debug_image | sent/s | answered/s | dropped | p50 [ms] | p99 [ms] | max [ms] | RSS start -> end [MB] |',
         '|---:|---|---:|---:|---:|---:|---:|---:|---|']
for r in rows:
    lines.append('| %g | %s | %.0f | %.0f | %.1f %% | %.3f | %.3f | %.3f | %.1f -> %.1f |' % (
        r['rate'], 'subscribed' if r['debug'] else 'no', r['sent_rate'], r['answered_rate'],
        100 * r['dropped_fraction'], r['p50_ms'], r['p99_ms'], r['max_ms'], r['rss_start_kb'] / 1024., r['rss_end_kb'] / 1024.))
open(os.path.join(out, 'latency.md'), 'w').write('\n'.join(lines) + '\n')
print('\n'.join(lines))
PY
