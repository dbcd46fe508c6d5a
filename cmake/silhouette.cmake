# Camera front end: the silhouette nodelet (camera image -> silhouette), its rostests and install rules.
# The core stage (src/core/background_subtraction.cpp) is in torso_tracker_core; it needs OpenCV's video
# module (BackgroundSubtractorMOG2/KNN), which the top-level find_package does not list.
find_package(OpenCV REQUIRED COMPONENTS video)
target_link_libraries(torso_tracker_core PUBLIC opencv_video)

# The nodelet is a class of the existing plugin library (nodelet_plugins.xml: lib/libtorso_tracker_nodelet).
target_sources(torso_tracker_nodelet PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src/ros/silhouette_nodelet.cpp)
add_dependencies(torso_tracker_nodelet ${PROJECT_NAME}_gencfg)

install(PROGRAMS scripts/generate_camera_bag.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Encodings, malformed images, header copy, laziness: the nodelet on its own.
  add_rostest(test/ros/silhouette_nodelet.test)
  # camera_pipeline.launch on a generated camera bag: one TorsoStamped per frame, torso IoU floor.
  add_rostest(test/ros/camera_pipeline.test)
  # track_bag --camera on generated camera videos, PNG folders and bags.
  add_rostest(test/ros/track_bag_camera.test)
endif()

# Offline front end: track_bag --camera runs the same stage before the tracker (src/ros/camera_front_end.cpp)
# and finds config/silhouette.yaml through roslib.
find_package(roslib REQUIRED)
target_sources(torso_tracker_ros PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src/ros/camera_front_end.cpp)
target_include_directories(track_bag PRIVATE ${roslib_INCLUDE_DIRS})
target_link_libraries(track_bag ${roslib_LIBRARIES})
