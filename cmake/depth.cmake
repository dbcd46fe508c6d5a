# Depth front end (issue 18): the core stage depth image -> silhouette, deprojection of the torso into 3-D.
target_sources(torso_tracker_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src/core/depth_silhouette.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../src/core/torso_position.cpp)

# Its parameter table (cfg/DepthSilhouette.cfg) as the X-macro header torso_tracker/DepthSilhouetteParams.h.
set(TORSO_TRACKER_DEPTH_TABLE ${CMAKE_CURRENT_BINARY_DIR}/param_tables/torso_tracker/DepthSilhouetteParams.h)
add_custom_command(OUTPUT ${TORSO_TRACKER_DEPTH_TABLE}
  COMMAND ${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/gen_param_table.py
          ${CMAKE_CURRENT_SOURCE_DIR}/cfg/DepthSilhouette.cfg ${TORSO_TRACKER_DEPTH_TABLE} TORSO_TRACKER_DEPTH_PARAMS
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cfg/DepthSilhouette.cfg ${CMAKE_CURRENT_SOURCE_DIR}/scripts/gen_param_table.py)
add_custom_target(torso_tracker_depth_param_table DEPENDS ${TORSO_TRACKER_DEPTH_TABLE})
add_dependencies(torso_tracker_core torso_tracker_depth_param_table)

# The nodelet torso_tracker/depth_silhouette: a class of the plugin library (nodelet_plugins.xml).
target_sources(torso_tracker_nodelet PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src/ros/depth_silhouette_nodelet.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../src/ros/torso_position_nodelet.cpp)
install(PROGRAMS scripts/generate_depth_bag.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# The torso in 3-D on the messages (camera_info through image_geometry, rviz markers): in the ROS layer.
find_package(image_geometry REQUIRED)
find_package(visualization_msgs REQUIRED)
target_sources(torso_tracker_ros PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src/ros/depth_positions.cpp)
target_include_directories(torso_tracker_ros PUBLIC ${image_geometry_INCLUDE_DIRS} ${visualization_msgs_INCLUDE_DIRS})
target_link_libraries(torso_tracker_ros ${image_geometry_LIBRARIES})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_depth_positions test/ros/test_depth_positions.cpp)
  target_link_libraries(test_depth_positions torso_tracker_ros)
endif()
if(CATKIN_ENABLE_TESTING)
  # Encodings, malformed images, header copy: the depth nodelet on its own.
  add_rostest(test/ros/depth_silhouette_nodelet.test)
endif()
