#!/bin/bash
# Builds the libFuzzer harnesses (clang, ASan + UBSan) against the core sources (fuzz_params also against
# the parameter reader, src/ros/parameters.cpp) and runs each for
# FUZZ_SECONDS (default 30). Crashing inputs are written to fuzz/crashes/ and kept as regression cases:
# every file in fuzz/regressions/<harness>/ is replayed first.
# Writes a JUnit file to $1 (optional) so `make test` counts the runs.
set -eo pipefail
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
OUT=${FUZZ_BUILD:-$ROOT/build/fuzz}
SECONDS_EACH=${FUZZ_SECONDS:-30}
JUNIT=${1:-}
# FUZZ_JOBS compilers at a time (default JOBS, else 2: every object at once was 21 clang processes of up to 1 GB).
JOBS_MAX=${FUZZ_JOBS:-${JOBS:-2}}
throttle() { while [ "$(jobs -rp | wc -l)" -ge "$JOBS_MAX" ]; do wait -n || true; done; }
mkdir -p "$OUT" "$ROOT/fuzz/crashes"
# The frozen confidence model compiled in as src/core/confidence.cpp's default (CMake does the same, issue 14).
mkdir -p "$OUT/generated"
{ printf 'static const char* const kDefaultConfidenceModelYaml = R"torso_model('; cat "$ROOT/config/confidence_model.yaml"
  printf ')torso_model";\n'; } > "$OUT/generated/confidence_model_default.inc.tmp"
cmp -s "$OUT/generated/confidence_model_default.inc.tmp" "$OUT/generated/confidence_model_default.inc" ||
  mv "$OUT/generated/confidence_model_default.inc.tmp" "$OUT/generated/confidence_model_default.inc"
# The parameter tables of cfg/*.cfg as pipeline.cpp and parameters.cpp include them (CMake does the same).
mkdir -p "$OUT/generated/torso_tracker"
for table in TorsoTracker:TORSO_TRACKER_PARAMS Silhouette:TORSO_TRACKER_SILHOUETTE_PARAMS \
             DepthSilhouette:TORSO_TRACKER_DEPTH_PARAMS TorsoPosition:TORSO_TRACKER_POSITION_PARAMS; do
  /usr/bin/python3 "$ROOT/scripts/gen_param_table.py" "$ROOT/cfg/${table%%:*}.cfg" \
    "$OUT/generated/torso_tracker/${table%%:*}Params.h" "${table##*:}"
done
FLAGS="-std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -frounding-math -I$ROOT/include -I$OUT/generated -I/usr/include/opencv4"
CORE=$(cd "$ROOT/src/core" && ls *.cpp | sed "s/\.cpp$//")  # every core stage
objs=()
for f in $CORE; do
  o="$OUT/$f.o"
  if [ ! -f "$o" ] || [ "$ROOT/src/core/$f.cpp" -nt "$o" ] || { [ "$f" = confidence ] && [ "$OUT/generated/confidence_model_default.inc" -nt "$o" ]; } || { [ "$f" = pipeline ] && [ "$OUT/generated/torso_tracker/TorsoTrackerParams.h" -nt "$o" ]; } || [ -n "$(find "$ROOT/include" "$ROOT/src/core" -name '*.hpp' -newer "$o")" ]; then
    throttle; clang++ $FLAGS -fsanitize=fuzzer-no-link -c "$ROOT/src/core/$f.cpp" -o "$o" &
  fi
  objs+=("$o")
done
wait
LIBS="-lopencv_core -lopencv_imgproc -lopencv_video -lgmp -lmpfr"
# The parameter reader (src/ros/parameters.cpp) needs the dynamic_reconfigure headers of a catkin build.
DEVEL=${FUZZ_DEVEL:-$ROOT/.devel}
ROS_LIBS="-ldynamic_reconfigure_config_init_mutex -lroscpp -lrosconsole -lroscpp_serialization -lrostime -lxmlrpcpp \
  -lcpp_common -lyaml-cpp -lboost_system"
harnesses=(fuzz_pipeline fuzz_segmentation)
# track_bag's input readers (src/ros/track_bag/{source,bag_source,folder_source,video_source,png_header}.cpp,
# through src/ros/track_bag/source.hpp)
# and the tracker's image conversion (src/ros/image_input.cpp) behind them.
INPUT_LIBS="-lopencv_imgcodecs -lopencv_videoio -lcv_bridge -lrosbag -lrosbag_storage -lroscpp_serialization \
  -lrostime -lcpp_common -lroslz4 -lbz2 -lboost_system -lboost_filesystem"
ROS_INC="-I/usr/include/xmlrpcpp -I/usr/include/pluginlib -I/usr/include/class_loader -I/usr/include/ament_index_cpp \
  -I/usr/include/rcpputils -I/usr/include/rcutils"  # rosbag's headers need these (as CMake's catkin_INCLUDE_DIRS)
input_objs=()
for f in track_bag/source track_bag/bag_guard track_bag/bag_source track_bag/folder_source track_bag/video_source \
  track_bag/png_header image_input; do
  o="$OUT/${f//\//_}.o"
  if [ ! -f "$o" ] || [ -n "$(find "$ROOT/src/ros/$f.cpp" "$ROOT/include" "$ROOT/src/ros/track_bag" -newer "$o" -name '*.*' | head -1)" ]; then
    throttle; clang++ $FLAGS $ROS_INC -fsanitize=fuzzer-no-link -c "$ROOT/src/ros/$f.cpp" -o "$o" &
  fi
  input_objs+=("$o")
done
wait
harnesses+=(fuzz_track_bag_png fuzz_track_bag_video fuzz_track_bag_bag)
# track_bag --depth-topic (src/ros/track_bag/depth_input.cpp: the camera_info reader and the depth front end, and
# src/ros/depth_positions.cpp behind it); the torso_tracker messages they include are a catkin build's.
depth_objs=()
if [ -f "$DEVEL/include/torso_tracker/TorsoArray.h" ]; then
  for f in track_bag/depth_input depth_positions; do
    o="$OUT/${f//\//_}.o"
    if [ ! -f "$o" ] || [ -n "$(find "$ROOT/src/ros/$f.cpp" "$ROOT/include" "$ROOT/src/ros/track_bag" -newer "$o" -name '*.*' | head -1)" ]; then
      throttle; clang++ $FLAGS $ROS_INC -I"$DEVEL/include" -fsanitize=fuzzer-no-link -c "$ROOT/src/ros/$f.cpp" -o "$o" &
    fi
    depth_objs+=("$o")
  done
  wait
  harnesses+=(fuzz_track_bag_depth)
else
  echo "fuzz_track_bag_depth: skipped (no $DEVEL/include/torso_tracker/TorsoArray.h: build the package first)"
fi
if [ -f "$DEVEL/include/torso_tracker/TorsoTrackerConfig.h" ]; then
  o="$OUT/parameters.o"
  if [ ! -f "$o" ] || [ -n "$(find "$ROOT/src/ros/parameters.cpp" "$ROOT/include" "$DEVEL/include/torso_tracker" \
       "$OUT/generated/torso_tracker" -newer "$o" -name '*.*' | head -1)" ]; then
    clang++ $FLAGS -I"$DEVEL/include" -fsanitize=fuzzer-no-link -c "$ROOT/src/ros/parameters.cpp" -o "$o"
  fi
  harnesses+=(fuzz_params)
else
  echo "fuzz_params: skipped (no $DEVEL/include/torso_tracker/TorsoTrackerConfig.h: build the package first)"
fi
# Builds one harness and seeds its corpus.
build_harness() {
  local h=$1 extra=() extra_libs=
  if [ "$h" = fuzz_params ]; then
    extra=("$OUT/parameters.o")
    extra_libs=$ROS_LIBS
  elif [ "$h" = fuzz_track_bag_depth ]; then
    extra=("${input_objs[@]}" "${depth_objs[@]}")
    extra_libs="$INPUT_LIBS -limage_geometry"
  elif [[ $h == fuzz_track_bag_* ]]; then
    extra=("${input_objs[@]}")
    extra_libs=$INPUT_LIBS
  fi
  # Linked again only when the harness, an object or a header it may include is newer than it (make test's
  # prebuild links them before the hook runs them).
  if [ ! -f "$OUT/$h" ] || [ -n "$( { find "$ROOT/fuzz" -maxdepth 1 -newer "$OUT/$h" \( -name '*.?pp' -o -name run.sh \)
       find "${objs[@]}" "${extra[@]}" -newer "$OUT/$h"
       find "$ROOT/include" "$DEVEL/include/torso_tracker" -newer "$OUT/$h" -name '*.h*'; } 2>/dev/null | head -1)" ]; then
    clang++ $FLAGS $ROS_INC -I"$DEVEL/include" "$ROOT/fuzz/$h.cpp" "${objs[@]}" "${extra[@]}" $LIBS $extra_libs -o "$OUT/$h"
  fi
  mkdir -p "$OUT/corpus_$h" "$ROOT/fuzz/regressions/$h"
  # Seeds: the committed parameter files,
  [ "$h" = fuzz_params ] && cp -n "$ROOT"/config/*.yaml "$ROOT"/test/ros/params/*.yaml "$OUT/corpus_$h/" 2>/dev/null
  # and the regression inputs (for the input harnesses: small valid PNGs, a video, bags among them).
  find "$ROOT/fuzz/regressions/$h" -type f ! -name .keep -exec cp -n {} "$OUT/corpus_$h/" \;
}
# Replays the regression inputs, then fuzzes for SECONDS_EACH; writes "status runs" to $OUT/$h.result.
run_harness() {
  local h=$1 status=passed max_len=4096
  mapfile -t cases < <(find "$ROOT/fuzz/regressions/$h" -type f ! -name .keep)
  if [ ${#cases[@]} -gt 0 ]; then
    "$OUT/$h" "${cases[@]}" > "$OUT/$h.replay.log" 2>&1 || status=failed
  fi
  local leaks=1
  if [[ $h == fuzz_track_bag_bag || $h == fuzz_track_bag_depth || $h == fuzz_track_bag_video ]]; then
    max_len=16384  # the seed bag is 9 KB
    [ "$h" = fuzz_track_bag_depth ] && max_len=32768  # CameraInfo's definition: the depth seeds are 20-30 KB
    # The leak check after each input was a third of their time, and what it found was in system libraries
    # (libusb through OpenCV's camera backends).
    leaks=0
  fi
  if [ $status = passed ]; then
    "$OUT/$h" -max_total_time="$SECONDS_EACH" -rss_limit_mb=4096 -max_len=$max_len -timeout=10 -detect_leaks=$leaks \
      -artifact_prefix="$ROOT/fuzz/crashes/$h-" "$OUT/corpus_$h" > "$OUT/$h.log" 2>&1 || status=failed
  fi
  local runs
  runs=$( (grep -oE '^#[0-9]+' "$OUT/$h.log" 2>/dev/null || true) | tail -1 | tr -d '#')
  echo "$status ${runs:-0}" > "$OUT/$h.result"
}
selected=()
for h in "${harnesses[@]}"; do
  # FUZZ_ONLY="fuzz_params ...": those harnesses alone
  [ -n "${FUZZ_ONLY:-}" ] && [[ " $FUZZ_ONLY " != *" $h "* ]] && continue
  build_harness "$h"
  selected+=("$h")
done
# FUZZ_BUILD_ONLY=1: build the harnesses and seed their corpora, run nothing (make test's prebuild, issue 17).
if [ -n "${FUZZ_BUILD_ONLY:-}" ]; then echo "fuzz: ${#selected[@]} harnesses built in $OUT"; exit 0; fi
# FUZZ_PARALLEL harnesses at a time (default 1; `make fuzz` runs 2, one a core).
PARALLEL=${FUZZ_PARALLEL:-1}
for h in "${selected[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$PARALLEL" ]; do sleep 0.5; done
  rm -f "$OUT/$h.result"
  run_harness "$h" &
done
wait
results=()
total=0
for h in "${selected[@]}"; do
  read -r status runs < "$OUT/$h.result" || { status=failed; runs=0; }
  echo "$h: $status, $runs inputs in ${SECONDS_EACH}s ($((runs / SECONDS_EACH))/s; log: $OUT/$h.log)"
  results+=("$h:$status:$runs")
  total=$((total + runs))
done
echo "fuzz: $total inputs in total, ${#selected[@]} harnesses of ${SECONDS_EACH}s, $PARALLEL at a time"
if [ -n "$JUNIT" ]; then
  mkdir -p "$(dirname "$JUNIT")"
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo "<testsuite name=\"fuzz\" tests=\"${#results[@]}\">"
    for r in "${results[@]}"; do
      IFS=: read -r name st n <<< "$r"
      if [ "$st" = passed ]; then
        echo "  <testcase classname=\"fuzz\" name=\"${name}_survives_${SECONDS_EACH}s\"/>"
      else
        echo "  <testcase classname=\"fuzz\" name=\"${name}_survives_${SECONDS_EACH}s\"><failure message=\"crash, see fuzz/crashes and $OUT/$name.log\"/></testcase>"
      fi
    done
    echo "</testsuite>"
  } > "$JUNIT"
fi
for r in "${results[@]}"; do [[ $r == *:failed:* ]] && exit 1; done
exit 0
