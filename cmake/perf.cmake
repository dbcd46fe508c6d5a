# Performance tools (issue 6): benchmarks and the nodelet latency probe. Nothing here is built by default.
#   make -C BUILD bench_pipeline bench_tracker bench_depth latency_probe
if(benchmark_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_tracker.cpp)
  add_executable(bench_tracker EXCLUDE_FROM_ALL bench/bench_tracker.cpp)
  target_link_libraries(bench_tracker torso_tracker_core benchmark::benchmark)
endif()
# The depth front end per frame at 320x240 and 640x480 against issue 18's 0.5 ms (make bench-depth).
if(benchmark_FOUND)
  add_executable(bench_depth EXCLUDE_FROM_ALL bench/bench_depth.cpp)
  target_link_libraries(bench_depth torso_tracker_core benchmark::benchmark)
endif()

# Publishes mono8 frames at a rate into the nodelet hosted in the same process and times the TorsoStamped.
add_executable(latency_probe EXCLUDE_FROM_ALL src/tools/latency_probe.cpp)
target_link_libraries(latency_probe ${catkin_LIBRARIES} ${OpenCV_LIBS})
target_include_directories(latency_probe PRIVATE include bench ${OpenCV_INCLUDE_DIRS})  # bench/stick_figure.hpp
add_dependencies(latency_probe ${PROJECT_NAME}_generate_messages_cpp torso_tracker_nodelet)

# Fixed frame count through Pipeline::process for callgrind instruction counts (docs/performance.md section 9).
add_executable(callgrind_frames EXCLUDE_FROM_ALL bench/callgrind_frames.cpp)
target_link_libraries(callgrind_frames torso_tracker_core ${OpenCV_LIBS})
target_include_directories(callgrind_frames PRIVATE include bench ${OpenCV_INCLUDE_DIRS})
