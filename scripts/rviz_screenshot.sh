#!/bin/bash
# rviz_screenshot.sh [--install] [--depth] [OUT.png]: renders rviz/torso_tracker.rviz under Xvfb and saves a
# screenshot of the screen.
#   default   launch/demo.launch plays rosbag/demo.bag (looped) through the nodelet (docs/images/rviz.png):
#             proves the saved rviz configuration shows /debug_image without a real display.
#   --depth   launch/depth_demo.launch plays a depth bag of scripts/generate_depth_bag.py (seed DEPTH_SEED,
#             default 5: walk_across, made in a temporary folder, deterministic) through depth_silhouette ->
#             torso_tracker -> torso_position (docs/images/rviz_depth.png): the screenshot is taken once
#             /torso_markers has carried a torso box in DEPTH_FRAMES (default 40) messages, so the 3-D view
#             shows the box and the track id in the depth camera's frame, beside the debug and depth images.
#
#   scripts/rviz_screenshot.sh --install      first install rviz, Xvfb, xauth, ImageMagick, Mesa (apt)
#   BUILD=/tmp/b scripts/rviz_screenshot.sh   devel space of that build (default: the Makefile's .devel)
#   WAIT=12                                   seconds between rviz start and the screenshot (default mode)
#
# Everything it starts (Xvfb, roscore, roslaunch) runs on a free display / port and is stopped at the end.
set -eo pipefail
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
REPO=$(cd "$(dirname "$0")/.." && pwd)
OPTIONAL_PACKAGES=(rviz xvfb xauth imagemagick libgl1-mesa-dri)

if [ "$1" = "--install" ]; then
  shift
  "$REPO/scripts/install_deps.sh" "${OPTIONAL_PACKAGES[@]}"
fi
MODE=demo
if [ "$1" = "--depth" ]; then
  MODE=depth
  shift
fi
if [ $MODE = depth ]; then OUT=${1:-$REPO/docs/images/rviz_depth.png}; else OUT=${1:-$REPO/docs/images/rviz.png}; fi
WAIT=${WAIT:-12}
for tool in Xvfb rviz import convert; do
  command -v $tool >/dev/null || { echo "rviz_screenshot: $tool missing; run: $0 --install" >&2; exit 1; }
done
SETUP=
for s in "${BUILD:+$BUILD/devel/setup.bash}" "$REPO/.devel/setup.bash" "$REPO/build/devel/setup.bash"; do
  [ -n "$s" ] && [ -f "$s" ] && { SETUP=$s; break; }
done
[ -n "$SETUP" ] || { echo "rviz_screenshot: no devel space; run make build (or set BUILD)" >&2; exit 1; }
source "$SETUP"

WORK=$(mktemp -d /tmp/rviz_screenshot.XXXXXX)
export ROS_HOME=$WORK/ros_home ROS_LOG_DIR=$WORK/log
PIDS=()
cleanup() {
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do
    kill -INT "${PIDS[i]}" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "${PIDS[i]}" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "${PIDS[i]}" 2>/dev/null || true
  done
}
trap cleanup EXIT

# A free X display and a free ROS port.
DISPLAY_NUM=
for n in $(seq 90 140); do
  [ -e /tmp/.X$n-lock ] || [ -e /tmp/.X11-unix/X$n ] || { DISPLAY_NUM=$n; break; }
done
[ -n "$DISPLAY_NUM" ] || { echo "rviz_screenshot: no free X display in :90..:140" >&2; exit 1; }
Xvfb :$DISPLAY_NUM -screen 0 1920x1080x24 -nolisten tcp > "$WORK/xvfb.log" 2>&1 &
PIDS+=($!)
export DISPLAY=:$DISPLAY_NUM
for _ in $(seq 50); do [ -e /tmp/.X11-unix/X$DISPLAY_NUM ] && break; sleep 0.1; done
[ -e /tmp/.X11-unix/X$DISPLAY_NUM ] || { cat "$WORK/xvfb.log" >&2; echo "rviz_screenshot: Xvfb did not start" >&2; exit 1; }

PORT=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("localhost", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$PORT
roscore -p "$PORT" > "$WORK/roscore.log" 2>&1 < /dev/null &
PIDS+=($!)
for _ in $(seq 100); do
  /usr/bin/python3 -c 'import rosgraph, sys; sys.exit(0 if rosgraph.is_master_online() else 1)' 2>/dev/null && break
  sleep 0.2
done

# Software OpenGL: Xvfb has no GPU. The bag loops at half speed so a frame is always on screen.
export LIBGL_ALWAYS_SOFTWARE=1
if [ $MODE = depth ]; then
  /usr/bin/python3 "$REPO/scripts/generate_depth_bag.py" --seed "${DEPTH_SEED:-5}" --out-dir "$WORK/depth" \
    > "$WORK/generate.log" 2>&1 || { cat "$WORK/generate.log" >&2; echo "rviz_screenshot: no depth bag" >&2; exit 1; }
  BAG=$(ls "$WORK"/depth/*.bag)
  roslaunch torso_tracker depth_demo.launch bag:="$BAG" rviz:=true loop:=true rate:=0.5 > "$WORK/launch.log" 2>&1 \
    < /dev/null &
else
  roslaunch torso_tracker demo.launch rviz:=true loop:=true rate:=0.5 > "$WORK/launch.log" 2>&1 < /dev/null &
fi
PIDS+=($!)
echo "rviz_screenshot: Xvfb :$DISPLAY_NUM, roscore :$PORT, waiting ${WAIT} s for rviz (logs in $WORK)"
sleep "$WAIT"
kill -0 "${PIDS[2]}" 2>/dev/null || { tail -30 "$WORK/launch.log" >&2; echo "rviz_screenshot: roslaunch exited" >&2; exit 1; }
grep -q "process\[rviz" "$WORK/launch.log" || { tail -30 "$WORK/launch.log" >&2; echo "rviz_screenshot: rviz not started" >&2; exit 1; }
if grep -q "process has died.*rviz" "$WORK/launch.log"; then
  tail -30 "$WORK/launch.log" >&2; echo "rviz_screenshot: rviz died" >&2; exit 1
fi
mkdir -p "$(dirname "$OUT")"
if [ $MODE = depth ]; then
  # The screen is grabbed right after the DEPTH_FRAMES-th MarkerArray with a torso box (rviz is the only
  # subscriber of /torso_markers besides this probe, so the whole pipeline runs for it).
  /usr/bin/python3 - "${DEPTH_FRAMES:-40}" "$DISPLAY" "$WORK/root.png" <<'PY' || { tail -30 "$WORK/launch.log" >&2; echo "rviz_screenshot: no torso markers while rviz runs" >&2; exit 1; }
import subprocess, sys, threading
import rospy
from visualization_msgs.msg import Marker, MarkerArray
want, display, png = int(sys.argv[1]), sys.argv[2], sys.argv[3]
rospy.init_node('rviz_screenshot_probe', anonymous=True, disable_signals=True)
seen, done = [0], threading.Event()
def on_markers(msg):
    boxes = [m for m in msg.markers if m.type == Marker.CUBE and m.action == Marker.ADD]
    if not boxes or done.is_set():
        return
    seen[0] += 1
    if seen[0] == want:
        rospy.sleep(0.3)  # rviz draws at 30 Hz
        subprocess.check_call(['import', '-display', display, '-window', 'root', png])
        p = boxes[0].pose.position
        print('rviz_screenshot: %d marker arrays with a torso box; track %d at (%.2f, %.2f, %.2f) m in %s'
              % (want, boxes[0].id, p.x, p.y, p.z, boxes[0].header.frame_id))
        done.set()
sub = rospy.Subscriber('/torso_markers', MarkerArray, on_markers, queue_size=1)
sys.exit(0 if done.wait(60) else 1)
PY
else
  # /debug_image must be flowing (rviz is its only subscriber, the nodelet draws it only then).
  /usr/bin/python3 - <<'PY' || { echo "rviz_screenshot: no /debug_image while rviz runs" >&2; exit 1; }
import rospy, sys
from sensor_msgs.msg import Image
rospy.init_node('rviz_screenshot_probe', anonymous=True, disable_signals=True)
msg = rospy.wait_for_message('/debug_image', Image, timeout=15)
print('rviz_screenshot: /debug_image %dx%d %s' % (msg.width, msg.height, msg.encoding))
PY
  sleep 2
  import -display "$DISPLAY" -window root "$WORK/root.png"
fi
# The screen is black around the rviz window: trim it, then a 128-colour palette keeps the file small.
convert "$WORK/root.png" -trim +repage -colors 128 -strip "PNG8:$OUT"
echo "rviz_screenshot: wrote $OUT ($(identify -format '%wx%h' "$OUT"), $(du -k "$OUT" | cut -f1) KB)"
