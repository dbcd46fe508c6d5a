#!/bin/bash
# rviz_screenshot.sh [OUT.png]: renders rviz/torso_tracker.rviz under Xvfb while launch/demo.launch plays
# rosbag/demo.bag (looped) through the nodelet, and saves a screenshot of the screen (default
# docs/images/rviz.png). Proves the saved rviz configuration shows /debug_image without a real display.
#
#   scripts/rviz_screenshot.sh --install      first install rviz, Xvfb, xauth, ImageMagick, Mesa (apt)
#   BUILD=/tmp/b scripts/rviz_screenshot.sh   devel space of that build (default: the Makefile's .devel)
#   WAIT=12                                   seconds between rviz start and the screenshot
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
OUT=${1:-$REPO/docs/images/rviz.png}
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
Xvfb :$DISPLAY_NUM -screen 0 1280x800x24 -nolisten tcp > "$WORK/xvfb.log" 2>&1 &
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
roslaunch torso_tracker demo.launch rviz:=true loop:=true rate:=0.5 > "$WORK/launch.log" 2>&1 < /dev/null &
PIDS+=($!)
echo "rviz_screenshot: Xvfb :$DISPLAY_NUM, roscore :$PORT, waiting ${WAIT} s for rviz (logs in $WORK)"
sleep "$WAIT"
kill -0 "${PIDS[2]}" 2>/dev/null || { tail -30 "$WORK/launch.log" >&2; echo "rviz_screenshot: roslaunch exited" >&2; exit 1; }
grep -q "process\[rviz" "$WORK/launch.log" || { tail -30 "$WORK/launch.log" >&2; echo "rviz_screenshot: rviz not started" >&2; exit 1; }
if grep -q "process has died.*rviz" "$WORK/launch.log"; then
  tail -30 "$WORK/launch.log" >&2; echo "rviz_screenshot: rviz died" >&2; exit 1
fi
# /debug_image must be flowing (rviz is its only subscriber, the nodelet draws it only then).
/usr/bin/python3 - <<'PY' || { echo "rviz_screenshot: no /debug_image while rviz runs" >&2; exit 1; }
import rospy, sys
from sensor_msgs.msg import Image
rospy.init_node('rviz_screenshot_probe', anonymous=True, disable_signals=True)
msg = rospy.wait_for_message('/debug_image', Image, timeout=15)
print('rviz_screenshot: /debug_image %dx%d %s' % (msg.width, msg.height, msg.encoding))
PY
sleep 2
mkdir -p "$(dirname "$OUT")"
import -display "$DISPLAY" -window root "$WORK/root.png"
# The screen is black around the rviz window: trim it, then a 128-colour palette keeps the file small.
convert "$WORK/root.png" -trim +repage -colors 128 -strip "PNG8:$OUT"
echo "rviz_screenshot: wrote $OUT ($(identify -format '%wx%h' "$OUT"), $(du -k "$OUT" | cut -f1) KB)"
