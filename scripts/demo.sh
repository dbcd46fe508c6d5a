#!/bin/bash
# Demo: plays rosbag/demo.bag through the torso_tracker nodelet with its own roscore on a free port,
# records /torso and /torsos, saves a few debug images as PNG and prints a summary. RVIZ=1 also opens rviz.
# Everything started here is stopped on exit, also on failure or Ctrl-C.
set -eo pipefail                    # not -u: setup.bash reads unset variables
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${BUILD:-$REPO/build}
BAG=${BAG:-$REPO/rosbag/demo.bag}
TOPIC=${TOPIC:-/silhouette}
OUT=${OUT:-$REPO/demo_out/$(date +%Y%m%d-%H%M%S)}
PNGS=${PNGS:-5}

[ -f "$BUILD/devel/setup.bash" ] || { echo "demo: $BUILD/devel/setup.bash missing: run 'make build'" >&2; exit 1; }
[ -f "$BAG" ] || { echo "demo: no bag $BAG" >&2; exit 1; }
mkdir -p "$OUT/png"
source "$BUILD/devel/setup.bash"
PORT=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("localhost", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$PORT
export ROS_HOME=$OUT/ros_home ROS_LOG_DIR=$OUT/log
LOG=$OUT/demo.log
: > "$LOG"

PIDS=()
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  # Reverse start order: recorders and launch before the master.
  for ((i=${#PIDS[@]}-1; i>=0; i--)); do
    kill -INT "${PIDS[i]}" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "${PIDS[i]}" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "${PIDS[i]}" 2>/dev/null || true
  done
  wait 2>/dev/null || true
  [ $rc -eq 0 ] || echo "demo: failed (rc $rc); log: $LOG" >&2
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

wait_for() {  # wait_for SECONDS DESCRIPTION COMMAND...
  local seconds=$1 what=$2; shift 2
  for _ in $(seq $((seconds * 10))); do "$@" >/dev/null 2>&1 && return 0; sleep 0.1; done
  echo "demo: timed out waiting for $what (log: $LOG)" >&2; return 1
}
subscribed() {  # subscribed TOPIC: someone subscribes it
  /usr/bin/python3 - "$1" <<'PY'
import sys, rosgraph
state = rosgraph.Master('/demo').getSystemState()
sys.exit(0 if any(t == sys.argv[1] and s for t, s in state[1]) else 1)
PY
}

echo "demo: roscore on port $PORT, output in $OUT"
roscore -p "$PORT" >>"$LOG" 2>&1 < /dev/null &
PIDS+=($!)
wait_for 30 "the ROS master" rostopic list

# A queue deep enough for the whole bag: the demo shows every frame, also on a busy machine.
roslaunch torso_tracker torso_tracker.launch image:="$TOPIC" queue_size:=100 >>"$LOG" 2>&1 < /dev/null &
PIDS+=($!)
# rosrun execs the C++ recorder: the rosbag wrapper script mishandles SIGINT in a background job.
rosrun rosbag record -q -O "$OUT/torso.bag" /torso /torsos __name:=demo_torso_recorder >>"$LOG" 2>&1 < /dev/null &
PIDS+=($!)
FRAMES_IN=$(/usr/bin/python3 -c 'import sys, rosbag; print(rosbag.Bag(sys.argv[1]).get_message_count(topic_filters=[sys.argv[2]]))' "$BAG" "$TOPIC")
# Saves PNGS debug images spread over the bag (the debug image is drawn only while this subscribes).
/usr/bin/python3 - "$OUT/png" "$PNGS" "$FRAMES_IN" >>"$LOG" 2>&1 <<'PY' &
import os, signal, sys
import numpy as np, cv2, rospy
from sensor_msgs.msg import Image
out, wanted, total = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
keep = set(int(round(i)) for i in np.linspace(0, max(total - 1, 0), wanted)) if wanted > 0 else set()
count = [0]
def on_image(m):
    i = count[0]
    count[0] += 1
    if i in keep and m.encoding == 'bgr8':
        img = np.frombuffer(m.data, np.uint8).reshape(m.height, m.step)[:, :m.width * 3].reshape(m.height, m.width, 3)
        cv2.imwrite(os.path.join(out, 'debug_%04d.png' % i), img)
rospy.init_node('demo_png_saver', disable_signals=True)
signal.signal(signal.SIGINT, lambda *_: rospy.signal_shutdown('stopped'))
signal.signal(signal.SIGTERM, lambda *_: rospy.signal_shutdown('stopped'))
rospy.Subscriber('/debug_image', Image, on_image, queue_size=200)
rospy.spin()
PY
PIDS+=($!)
if [ "${RVIZ:-0}" = "1" ] && [ -z "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  echo "demo: RVIZ=1 but no DISPLAY: running headless" >&2
elif [ "${RVIZ:-0}" = "1" ]; then
  "$REPO/scripts/install_deps.sh" rviz
  rviz -d "$REPO/rviz/torso_tracker.rviz" >>"$LOG" 2>&1 < /dev/null &
  PIDS+=($!)
fi
# The nodelet is lazy: it subscribes the input once the recorders subscribe its outputs.
wait_for 30 "the tracker to subscribe $TOPIC" subscribed "$TOPIC"
wait_for 30 "the recorder" subscribed /torso
wait_for 30 "the recorder" subscribed /torsos
wait_for 30 "the PNG saver" subscribed /debug_image

echo "demo: playing $BAG"
t0=$(date +%s.%N)
rosbag play -q --wait-for-subscribers "$BAG" --topics "$TOPIC" >>"$LOG" 2>&1 < /dev/null
t1=$(date +%s.%N)
sleep 2  # let the last frames through the tracker and into the recorders

# Stop the recorder and the saver now (by PID) so the bag is closed before it is read.
for pid in "${PIDS[@]:2:2}"; do kill -INT "$pid" 2>/dev/null || true; done
for pid in "${PIDS[@]:2:2}"; do for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done; done

# Offline throughput of the same core on the same bag.
rosrun torso_tracker track_bag --quiet --input "$BAG" --output "$OUT/track_bag.bag" --topic "$TOPIC" \
  > "$OUT/track_bag.txt" 2>>"$LOG"

/usr/bin/python3 - "$BAG" "$TOPIC" "$OUT" "$PNGS" "$t0" "$t1" "$REPO" <<'PY'
import os, sys
import numpy as np, cv2, rosbag
bag, topic, out, pngs, t0, t1 = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6])
with rosbag.Bag(bag) as b:
    frames_in = b.get_message_count(topic_filters=[topic])
torso, times, track_ids, most = [], [], set(), 0
with rosbag.Bag(os.path.join(out, 'torso.bag')) as b:
    for topic_name, m, t in b.read_messages(topics=['/torso', '/torsos']):
        if topic_name == '/torsos':
            track_ids.update(x.track_id for x in m.torsos)
            most = max(most, len(m.torsos))
            continue
        torso.append(m)
        times.append(t.to_sec())
saved = sorted(f for f in os.listdir(os.path.join(out, 'png')) if f.endswith('.png'))
with_torso = [m for m in torso if m.box.width > 0]
mean_conf = sum(m.confidence for m in torso) / len(torso) if torso else 0.0
fps = (len(times) - 1) / (times[-1] - times[0]) if len(times) > 1 and times[-1] > times[0] else 0.0
# Accuracy of what the nodelet published, against the bag's ground truth (same metrics as scripts/evaluate).
sys.path.insert(0, os.path.join(sys.argv[7], 'scripts'))  # the package's, wherever the bag is
accuracy = 'no /torso_ground_truth in the bag'
try:
    from torso_eval import metrics
    with rosbag.Bag(bag) as b:
        truth = {m.header.stamp.to_nsec(): m for _, m, _ in b.read_messages(topics=['/torso_ground_truth'])}
    recs = []
    for m in torso:
        g = truth.get(m.header.stamp.to_nsec())
        if g is None:
            continue
        tb = (g.box.x_offset, g.box.y_offset, g.box.width, g.box.height)
        pb = (m.box.x_offset, m.box.y_offset, m.box.width, m.box.height)
        recs.append(metrics.frame_record(tb, g.confidence, pb, m.confidence))
    if recs:
        sc = metrics.score(recs)
        accuracy = 'mean IoU %.3f, IoU >= 0.5 in %.0f%% of %d visible frames' % (
            sc['mean_iou'] or 0.0, 100 * (sc['success'] or 0.0), sc['visible_frames'])
except Exception as e:  # the summary must print even when scoring cannot
    accuracy = 'not scored (%s)' % e
offline = open(os.path.join(out, 'track_bag.txt')).read().strip().splitlines()
offline_fps = next((l.split(':', 1)[1].strip() for l in offline if l.strip().startswith('fps:')), '?')
lines = [
    'torso_tracker demo',
    '  bag:              %s (%s)' % (bag, topic),
    '  frames in:        %d' % frames_in,
    '  frames out:       %d /torso (%d with a torso box)' % (len(torso), len(with_torso)),
    '  tracks:           %d ids on /torsos, at most %d in one frame' % (len(track_ids), most),
    '  mean confidence:  %.3f' % mean_conf,
    '  accuracy:         %s' % accuracy,
    '  fps (live):       %.1f /torso per second at bag rate, playback %.1f s' % (fps, t1 - t0),
    '  fps (offline):    %s (track_bag, same core, as fast as possible)' % offline_fps,
    '  output:           %s' % out,
    '    torso.bag       /torso and /torsos as published by the nodelet',
    '    png/            %d debug images' % len(saved),
    '    demo.log        roscore, nodelet and recorder output',
]
text = '\n'.join(lines)
print(text)
open(os.path.join(out, 'summary.txt'), 'w').write(text + '\n')
if len(torso) < frames_in:
    print('  note: %d frames were not answered live (see demo.log)' % (frames_in - len(torso)))
sys.exit(0 if torso else 3)
PY
