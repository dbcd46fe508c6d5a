#!/bin/bash
# test_install.sh XML [IBUILD]: configures a build of this repository in IBUILD (default build/.install-test)
# with CMAKE_INSTALL_PREFIX=IBUILD/prefix, runs its install target (`cmake --build IBUILD --target install`;
# the prefix is emptied first), then checks in a clean environment (env -i, only <prefix>/setup.bash
# sourced) that the package works from the install space. Writes one JUnit case per check to XML; exit
# status 1 when a check failed. Repeated runs rebuild incrementally.
# test_install.sh --build-only [IBUILD]: the same configure and a build of IBUILD's default target, nothing
# installed or checked (make test runs it ahead of the hook, at nice 19: issue 17).
# (catkin writes setup.bash & co. to the configure-time prefix: `cmake --install --prefix` would put them
# in the old prefix, hence a build of its own.)
set -eo pipefail
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
REPO=$(cd "$(dirname "$0")/.." && pwd)
BUILD_ONLY=
if [ "${1:-}" = --build-only ]; then BUILD_ONLY=1; XML=; else XML=${1:?usage: test_install.sh XML [IBUILD] | --build-only [IBUILD]}; fi
IBUILD=${2:-$REPO/build/.install-test}  # dot-named: roslaunch would find its launch files beside the source ones
mkdir -p "$IBUILD"
IBUILD=$(cd "$IBUILD" && pwd)
PREFIX=$IBUILD/prefix
case "$PREFIX" in /|/usr|/usr/*|/opt|/opt/*) echo "test_install: refusing prefix $PREFIX" >&2; exit 1 ;; esac
configure() {
  cmake -S "$REPO" -B "$IBUILD" -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
    -DPython3_EXECUTABLE=/usr/bin/python3 -DCATKIN_DEVEL_PREFIX="$IBUILD/devel" -DCATKIN_ENABLE_TESTING=OFF \
    -DCMAKE_INSTALL_PREFIX="$PREFIX"
}
if [ -n "$BUILD_ONLY" ]; then configure && cmake --build "$IBUILD" -- -j"${JOBS:-2}"; exit; fi
rm -rf "$PREFIX"
LOG=$IBUILD/test_install.log
: > "$LOG"

CASES=()
FAILED=0
esc() { sed 's/&/\&amp;/g; s/</\&lt;/g; s/>/\&gt;/g; s/"/\&quot;/g'; }
record() {  # record NAME STATUS(0=pass) OUTPUT
  local body=""
  if [ "$2" -ne 0 ]; then
    FAILED=$((FAILED + 1))
    body="<failure message=\"$(printf '%s' "$1 failed" | esc)\">$(printf '%s' "$3" | tail -c 4000 | esc)</failure>"
    echo "test_install: FAIL $1"; printf '%s\n' "$3" | tail -15 | sed 's/^/    /'
  else
    echo "test_install: ok   $1"
  fi
  CASES+=("  <testcase classname=\"install\" name=\"$1\">$body</testcase>")
}
# check NAME COMMAND...: runs COMMAND in a clean environment with only the install space sourced.
check() {
  local name=$1; shift
  local out rc=0
  out=$(cd / && env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME="$PREFIX/home" ROS_HOME="$PREFIX/ros_home" \
        PREFIX="$PREFIX" bash -c 'source "$PREFIX/setup.bash" && '"$*" 2>&1) || rc=$?
  printf '== %s (rc %s)\n%s\n' "$name" "$rc" "$out" >> "$LOG"
  record "$name" "$rc" "$out"
}
write_xml() {
  mkdir -p "$(dirname "$XML")"
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo "<testsuite name=\"install\" tests=\"${#CASES[@]}\" failures=\"$FAILED\">"
    printf '%s\n' "${CASES[@]}"
    echo '</testsuite>'
  } > "$XML"
}

rc=0
out=$( { configure && cmake --build "$IBUILD" --target install -- -j"${JOBS:-2}"; } 2>&1) || rc=$?
printf '== configure + install (rc %s)\n%s\n' "$rc" "$out" >> "$LOG"
if [ "$rc" -eq 0 ]; then
  [ -f "$PREFIX/setup.bash" ] || { rc=1; out="$out
no $PREFIX/setup.bash after the install"; }
  stray=$(printf '%s\n' "$out" | grep -E '^-- (Installing|Up-to-date): ' | grep -vF -- " $PREFIX/" || true)
  [ -z "$stray" ] || { rc=1; out="files installed outside $PREFIX:
$stray"; }
fi
record install_target_installs_into_the_prefix "$rc" "$out"
if [ "$rc" -ne 0 ]; then write_xml; exit 1; fi
mkdir -p "$PREFIX/home" "$PREFIX/ros_home"
SHARE=$PREFIX/share/torso_tracker

check rospack_finds_the_install_space '[ "$(rospack find torso_tracker)" = "$PREFIX/share/torso_tracker" ] || { echo "rospack find: $(rospack find torso_tracker 2>&1)"; false; }'
check rosmsg_shows_TorsoStamped 'rosmsg show torso_tracker/TorsoStamped | grep -q "sensor_msgs/RegionOfInterest box" && rosmsg show torso_tracker/TorsoStamped | head -5 && python3 -c "from torso_tracker.msg import TorsoStamped, Segment; print(TorsoStamped._type)"'
check msg_files_installed 'ls "$PREFIX/share/torso_tracker/msg/"TorsoStamped.msg "$PREFIX/share/torso_tracker/msg/"Segment.msg'
check nodelet_plugin_declared 'rospack plugins --attrib=plugin nodelet | grep -F "torso_tracker $PREFIX/share/torso_tracker/nodelet_plugins.xml" && lib=$(sed -n "s/.*library path=\"\([^\"]*\)\".*/\1/p" "$PREFIX/share/torso_tracker/nodelet_plugins.xml") && ls "$PREFIX/$lib.so"'
check nodelet_plugin_loads 'python3 - <<PY
import os, subprocess, sys
# The plain node hosts the nodelet through nodelet::Loader: loading the plugin from the install space is
# what fails if the library or the xml is not where pluginlib looks. It needs a master.
import socket
s = socket.socket(); s.bind(("localhost", 0)); port = s.getsockname()[1]; s.close()
env = dict(os.environ, ROS_MASTER_URI="http://localhost:%d" % port)
core = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
try:
    import rosgraph, time
    os.environ["ROS_MASTER_URI"] = env["ROS_MASTER_URI"]
    for _ in range(100):
        if rosgraph.is_master_online():
            break
        time.sleep(0.2)
    node = subprocess.Popen(["rosrun", "torso_tracker", "torso_tracker_node"], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    ok = False
    for _ in range(100):
        time.sleep(0.2)
        if node.poll() is not None:
            break
        topics = subprocess.run(["rostopic", "list"], env=env, stdout=subprocess.PIPE, universal_newlines=True).stdout
        if "/torso_tracker_node/parameter_descriptions" in topics or "/torso" in topics.split():
            ok = True
            break
    node.terminate()
    out = node.communicate(timeout=20)[0]
    print(out[-2000:])
    sys.exit(0 if ok else 1)
finally:
    core.terminate(); core.wait(timeout=20)
PY'
check rosrun_track_bag_help 'rosrun torso_tracker track_bag --help | grep -q "usage: rosrun torso_tracker track_bag"'
check track_bag_runs_on_the_installed_demo_bag 'rosrun torso_tracker track_bag --quiet --input "$PREFIX/share/torso_tracker/rosbag/demo.bag" --output "$PREFIX/out.bag" | tee /dev/stderr | grep -q "with a torso"'
check python_tools_run 'rosrun torso_tracker evaluate --help | grep -q "usage: evaluate" && rosrun torso_tracker generate_sequences.py --help | grep -q "usage: generate_sequences.py" && ls "$(catkin_find --first-only --libexec torso_tracker)/torso_eval/__init__.py"'
check launch_cfg_config_rviz_installed 'for f in launch/torso_tracker.launch launch/demo.launch cfg/TorsoTracker.cfg config/default.yaml rviz/torso_tracker.rviz package.xml; do ls "$PREFIX/share/torso_tracker/$f" || exit 1; done; roslaunch --files torso_tracker demo.launch | grep -q "$PREFIX/share/torso_tracker/launch/torso_tracker.launch"'
check everything_resolves_to_the_install_space 'for p in "$(rospack find torso_tracker)" "$(catkin_find --first-only --libexec torso_tracker)" "$(python3 -c "import torso_tracker, os; print(os.path.dirname(torso_tracker.__file__))")" "$(python3 -c "import torso_tracker.cfg.TorsoTrackerConfig as c, os; print(os.path.dirname(c.__file__))")"; do echo "$p"; case "$p" in "$PREFIX"/*) ;; *) echo "not in the install space: $p"; exit 1 ;; esac; done'

write_xml
echo "test_install: $((${#CASES[@]} - FAILED))/${#CASES[@]} checks passed (prefix $PREFIX, log $LOG, JUnit $XML)"
[ "$FAILED" -eq 0 ]
