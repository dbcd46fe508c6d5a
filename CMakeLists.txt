cmake_minimum_required(VERSION 3.13)  # add_link_options, target_link_options
project(torso_tracker)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
add_compile_options(-Wall -Wextra)

option(TORSO_TRACKER_SANITIZE "Build the core and its tests with ASan + UBSan" OFF)
if(TORSO_TRACKER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(catkin REQUIRED COMPONENTS
  roscpp nodelet pluginlib image_transport cv_bridge sensor_msgs geometry_msgs std_msgs
  dynamic_reconfigure message_generation rosbag roslib)
# video: BackgroundSubtractorMOG2/KNN (src/core/background_subtraction.cpp); videoio: track_bag's reader.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio video)
find_package(CGAL REQUIRED)
# The generated Python messages and the libraries go to the devel space's Python and lib folders. catkin's
# cached environment (the one ctest and catkin_make run_tests use) lists a folder only if it exists when it is
# written, so on a first configure the rostests' `import torso_tracker.msg` failed: make them and refresh the
# cache, as catkin_python_setup() does. (The Makefile used to configure twice for this.)
if(NOT EXISTS "${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION}" OR
   NOT EXISTS "${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_LIB_DESTINATION}")
  file(MAKE_DIRECTORY "${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION}"
                      "${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_LIB_DESTINATION}")
  safe_execute_process(COMMAND ${GENERATE_ENVIRONMENT_CACHE_COMMAND})
endif()
find_package(yaml-cpp REQUIRED)  # parameter files, read as rosparam's C++ side does (not OpenCV's FileStorage)

file(GLOB TORSO_TRACKER_MSGS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/msg ${CMAKE_CURRENT_SOURCE_DIR}/msg/*.msg)
add_message_files(FILES ${TORSO_TRACKER_MSGS})
generate_messages(DEPENDENCIES std_msgs sensor_msgs geometry_msgs)
file(GLOB TORSO_TRACKER_CFGS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/cfg/*.cfg)
generate_dynamic_reconfigure_options(${TORSO_TRACKER_CFGS})

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES torso_tracker_core torso_tracker_ros
  CATKIN_DEPENDS roscpp nodelet image_transport cv_bridge sensor_msgs geometry_msgs std_msgs
                 dynamic_reconfigure message_runtime rosbag
  DEPENDS OpenCV)

# ---- ROS-free core: OpenCV and CGAL only ----------------------------------------------------------
add_library(torso_tracker_core
  src/core/preprocessing.cpp
  src/core/fixed_gaussian.cpp     # pre-processing's Gaussian + threshold on the edge band only (issue 16)
  src/core/contour_sampling.cpp
  src/core/curve_reconstruction.cpp
  src/core/flow_segmentation.cpp
  src/core/narrowing_cuts.cpp
  src/core/torso_model.cpp
  src/core/matching.cpp
  src/core/body_labelling.cpp
  src/core/torso_carving.cpp
  src/core/inscribed_ball.cpp     # torso carving's chamfer ball without the distance image (issue 16)
  src/core/outer_contour.cpp      # its pieces' outlines traced without findContours' scan (issue 16)
  src/core/chamfer_row_avx2.cpp   # the ball's row step with AVX2 (chosen at run time)
  src/core/fixed_gaussian_avx2.cpp  # pre-processing's binary Gaussian row with AVX2 (chosen at run time)
  src/core/appearance.cpp        # colour of a figure for the association (issue 15)
  src/core/figure_tracking.cpp
  src/core/pipeline.cpp
  src/core/debug_drawing.cpp
  src/core/background_subtraction.cpp
  src/core/confidence.cpp
  src/core/depth_silhouette.cpp   # depth front end (issue 18): depth image -> silhouette
  src/core/depth_classify_avx2.cpp  # its AVX2 kernel (chosen at run time)
  src/core/binary_morphology.cpp  # its opening and closing on bit images
  src/core/torso_position.cpp     # deprojection of the torso into 3-D (issue 18)
  src/core/pixel_box.cpp)         # a box's pixels: the core's pixel-centre coordinates -> pixel counts (issue 15)
# The AVX2 kernels (the depth front end's, the inscribed ball's row step, the binary Gaussian's row): only those
# files get -mavx2 (no FMA, no contraction: the scalar rules' rounding); elsewhere they compile to stubs and the
# baseline SIMD runs.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/core/depth_classify_avx2.cpp src/core/chamfer_row_avx2.cpp
                              src/core/fixed_gaussian_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-ffp-contract=off")
endif()
# The frozen confidence model (config/confidence_model.yaml) compiled in as the default (issue 14).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/config/confidence_model.yaml)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/config/confidence_model.yaml TORSO_TRACKER_CONFIDENCE_MODEL)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/confidence_model_default.inc.tmp
  "static const char* const kDefaultConfidenceModelYaml = R\"torso_model(${TORSO_TRACKER_CONFIDENCE_MODEL})torso_model\";\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/generated/confidence_model_default.inc.tmp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/confidence_model_default.inc COPYONLY)
# The parameter tables (PARAMS of cfg/<Name>.cfg) as X-macro headers torso_tracker/<Name>Params.h: mapping,
# ranges and reset levels for the C++ side.
set(TORSO_TRACKER_TABLE_HEADERS)
foreach(table TorsoTracker:TORSO_TRACKER_PARAMS Silhouette:TORSO_TRACKER_SILHOUETTE_PARAMS
              DepthSilhouette:TORSO_TRACKER_DEPTH_PARAMS TorsoPosition:TORSO_TRACKER_POSITION_PARAMS)
  string(REPLACE ":" ";" table ${table})
  list(GET table 0 name)
  list(GET table 1 macro)
  set(header ${CMAKE_CURRENT_BINARY_DIR}/param_tables/torso_tracker/${name}Params.h)
  add_custom_command(OUTPUT ${header}
    COMMAND ${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/gen_param_table.py
            ${CMAKE_CURRENT_SOURCE_DIR}/cfg/${name}.cfg ${header} ${macro}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cfg/${name}.cfg ${CMAKE_CURRENT_SOURCE_DIR}/scripts/gen_param_table.py)
  list(APPEND TORSO_TRACKER_TABLE_HEADERS ${header})
endforeach()
add_custom_target(torso_tracker_param_tables DEPENDS ${TORSO_TRACKER_TABLE_HEADERS})
add_dependencies(torso_tracker_core torso_tracker_param_tables)
target_include_directories(torso_tracker_core PUBLIC include ${OpenCV_INCLUDE_DIRS}
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/param_tables> PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(torso_tracker_core PUBLIC ${OpenCV_LIBS} PRIVATE CGAL::CGAL)

# ---- ROS layer -----------------------------------------------------------------------------------
include_directories(include ${catkin_INCLUDE_DIRS})
# The torso in 3-D on the messages (issue 18: camera_info through image_geometry, rviz markers).
find_package(image_geometry REQUIRED)
find_package(visualization_msgs REQUIRED)

add_library(torso_tracker_ros src/ros/conversions.cpp src/ros/parameters.cpp src/ros/image_input.cpp
  src/ros/frame_processor.cpp src/ros/lazy_input.cpp src/ros/exceptions.cpp src/ros/feature_csv.cpp
  src/ros/camera_front_end.cpp src/ros/depth_positions.cpp)
target_include_directories(torso_tracker_ros PUBLIC ${image_geometry_INCLUDE_DIRS} ${visualization_msgs_INCLUDE_DIRS})
target_link_libraries(torso_tracker_ros torso_tracker_core yaml-cpp ${catkin_LIBRARIES} ${image_geometry_LIBRARIES})
add_dependencies(torso_tracker_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

# One plugin library, every nodelet a class of it (nodelet_plugins.xml: lib/libtorso_tracker_nodelet).
add_library(torso_tracker_nodelet src/ros/torso_tracker_nodelet.cpp src/ros/silhouette_nodelet.cpp
  src/ros/depth_silhouette_nodelet.cpp src/ros/torso_position_nodelet.cpp)
target_link_libraries(torso_tracker_nodelet torso_tracker_ros ${catkin_LIBRARIES})

add_executable(torso_tracker_node src/ros/torso_tracker_node.cpp)
target_link_libraries(torso_tracker_node ${catkin_LIBRARIES})

# track_bag: the command line, the run, one file per input source (behind track_bag/source.hpp), the output.
add_executable(track_bag src/ros/track_bag/main.cpp src/ros/track_bag/options.cpp src/ros/track_bag/run.cpp
  src/ros/track_bag/source.cpp src/ros/track_bag/bag_source.cpp src/ros/track_bag/folder_source.cpp
  src/ros/track_bag/video_source.cpp src/ros/track_bag/png_header.cpp src/ros/track_bag/depth_input.cpp
  src/ros/track_bag/bag_guard.cpp)
# bag_guard.cpp decompresses chunks to walk them as rosbag will (libbz2, roslz4: rosbag_storage's own).
target_link_libraries(track_bag torso_tracker_ros ${catkin_LIBRARIES} bz2 roslz4)

install(TARGETS torso_tracker_core torso_tracker_ros torso_tracker_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS torso_tracker_node track_bag RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch cfg config rviz rosbag DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(PROGRAMS scripts/generate_sequences.py scripts/evaluate scripts/generate_camera_bag.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION} OPTIONAL)
install(PROGRAMS scripts/generate_depth_bag.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---- Benchmarks (make bench) ---------------------------------------------------------------------
find_package(benchmark QUIET)
if(benchmark_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_pipeline.cpp)
  add_executable(bench_pipeline EXCLUDE_FROM_ALL bench/bench_pipeline.cpp)
  target_link_libraries(bench_pipeline torso_tracker_core benchmark::benchmark)
endif()

# ---- Tests ---------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB CORE_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/test/core/test_*.cpp)
  catkin_add_gtest(test_core test/core/main.cpp ${CORE_TESTS})
  target_link_libraries(test_core torso_tracker_core)  # the core only: no ROS

  catkin_add_gtest(test_conversions test/ros/test_conversions.cpp)
  target_link_libraries(test_conversions torso_tracker_ros)
  target_compile_definitions(test_conversions PRIVATE TORSO_TRACKER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

  add_rostest_gtest(test_nodelet test/ros/nodelet.test test/ros/test_nodelet.cpp)
  target_link_libraries(test_nodelet torso_tracker_ros ${catkin_LIBRARIES})
  add_dependencies(test_nodelet ${PROJECT_NAME}_generate_messages_cpp)
  add_rostest(test/ros/bag_playback.test)
  add_rostest(test/ros/track_bag.test)
  set_tests_properties(_ctest_${PROJECT_NAME}_rostest_test_ros_track_bag.test PROPERTIES COST 20)  # seconds (ctest -j order)
  # Launch-file YAML with hostile values: rejected alone, rosparam and dynparam report what runs.
  add_rostest(test/ros/launch_params.test)
  # The silhouette nodelet on its own: encodings, malformed images, header copy, laziness.
  add_rostest(test/ros/silhouette_nodelet.test)
  # camera_pipeline.launch on a generated camera bag: one TorsoStamped per frame, torso IoU floor.
  add_rostest(test/ros/camera_pipeline.test)
  # Two people in other clothes crossing, live: ids held by the colours the tracker reads from the camera
  # (measured mean id share 0.94; 0.51 when no camera image reaches the tracker).
  add_rostest(test/ros/camera_pipeline.test ARGS motion:=cross_two seed:=2 frames:=90 min_mean_iou:=0.5 min_id_share:=0.8)
  # track_bag --camera on generated camera videos, PNG folders and bags.
  add_rostest(test/ros/track_bag_camera.test)
  # Depth (issue 18): the 3-D positions, and the depth nodelet on its own (encodings, malformed images, header).
  catkin_add_gtest(test_depth_positions test/ros/test_depth_positions.cpp)
  target_link_libraries(test_depth_positions torso_tracker_ros)
  target_compile_definitions(test_depth_positions PRIVATE TORSO_TRACKER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_rostest(test/ros/depth_silhouette_nodelet.test)
  add_dependencies(tests torso_tracker_nodelet torso_tracker_node track_bag)

  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch)  # every launch file parses and names existing packages and nodes
endif()

# ---- Feature modules: each adds only its own targets, tests and install rules ---------------------
include(cmake/reliability.cmake)  # reliability rostests (docs/reliability.md)
include(cmake/perf.cmake)         # benchmarks and the latency probe, not built by default
include(cmake/install.cmake)      # install rules the install-space check needs
