#!/bin/bash
# The package as a user gets it: a fresh catkin workspace, the committed branch cloned into ws/src, then
#   catkin_make; catkin_make run_tests; catkin_test_results
# on the first try (no second configure, no --force-cmake). catkin_make run_tests exits 0 even when tests
# fail, so catkin_test_results decides. Tests the committed HEAD, not the work tree.
#   scripts/test_workspace.sh                 every test (as long as make test)
#   TESTS="run_tests_torso_tracker_rostest_test_ros_bag_playback.test ..." scripts/test_workspace.sh
#                                             only those run_tests_* targets (`make -C ws/build help`)
#   WS=/tmp/ws scripts/test_workspace.sh      that folder (emptied first); default a new /tmp/torso_ws.XXXXXX
set -eo pipefail
export PATH=/usr/sbin:/usr/bin:/sbin:/bin  # Debian's ROS needs /usr/bin/python3
# A clean environment: a sourced devel space would put a second torso_tracker on the package path.
unset ROS_PACKAGE_PATH CMAKE_PREFIX_PATH PYTHONPATH LD_LIBRARY_PATH PKG_CONFIG_PATH ROSLISP_PACKAGE_DIRECTORIES
REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
JOBS=${JOBS:-2}
if [ -n "$WS" ]; then rm -rf "$WS"; mkdir -p "$WS"; else WS=$(mktemp -d /tmp/torso_ws.XXXXXX); fi
export ROS_HOME=$WS/ros_home
branch=$(git -C "$REPO" rev-parse --abbrev-ref HEAD)
mkdir -p "$WS/src" "$ROS_HOME"
git clone -q --branch "$branch" "$REPO" "$WS/src/torso_tracker"
echo "test_workspace: $WS, torso_tracker at $(git -C "$WS/src/torso_tracker" log --oneline -1)"
cd "$WS"
catkin_make -j"$JOBS" -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 > "$WS/catkin_make.log" 2>&1 ||
  { tail -n 40 "$WS/catkin_make.log"; echo "test_workspace: catkin_make failed ($WS/catkin_make.log)"; exit 1; }
# Not sourced before run_tests: the tests must run from catkin's cached environment alone, as for a user who
# runs the two commands in a row (that is where the first-configure bug showed).
catkin_make -j"$JOBS" ${TESTS:-run_tests} > "$WS/run_tests.log" 2>&1 ||
  { tail -n 40 "$WS/run_tests.log"; echo "test_workspace: catkin_make ${TESTS:-run_tests} failed ($WS/run_tests.log)"; exit 1; }
rc=0
catkin_test_results build/test_results || rc=$?
echo "test_workspace: catkin_test_results exit $rc (logs in $WS)"
exit $rc
