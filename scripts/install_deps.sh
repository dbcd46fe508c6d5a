#!/bin/bash
# Installs the Debian 12 packages torso_tracker needs (ROS 1 from Debian, OpenCV, CGAL, test tools).
# Idempotent and non-interactive: does nothing when all are installed. Extra package names may be given
# as arguments (scripts/demo.sh passes rviz for RVIZ=1).
set -eo pipefail
export PATH=/usr/sbin:/usr/bin:/sbin:/bin

PACKAGES=(
  catkin libroscpp-dev ros-message-generation ros-message-runtime
  ros-std-msgs libstd-msgs-dev python3-std-msgs
  ros-sensor-msgs libsensor-msgs-dev python3-sensor-msgs
  ros-geometry-msgs libgeometry-msgs-dev python3-geometry-msgs
  libnodeletlib-dev libnodeletlib-tools
  libimage-transport-dev libcv-bridge-dev
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
  librosbag-dev python3-rosbag
  librostest-dev python3-rostest python3-roslaunch python3-rosmaster rosout rosbash
  libcgal-dev libgtest-dev libyaml-cpp-dev
  python3-rostopic python3-rosnode python3-rosmsg
  python3-opencv python3-numpy libbenchmark-dev
  opencv-doc python3-pil libroslib-dev  # vtest.avi for make evaluate, its GIF; track_bag finds config/ via roslib
  libimage-geometry-dev libvisualization-msgs-dev ros-visualization-msgs python3-visualization-msgs
  libmessage-filters-dev  # depth front end and the torso in 3-D (issue 18)
  cmake make g++ universal-ctags  # scripts/long_functions.py (make test)
  "$@"
)

missing=()
for p in "${PACKAGES[@]}"; do
  if [ "$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null)" != "installed" ]; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages are installed"
  exit 0
fi

echo "install_deps: installing ${#missing[@]} missing packages: ${missing[*]}"
SUDO=
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install_deps: not root and no sudo; install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo -n"
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}" < /dev/null
