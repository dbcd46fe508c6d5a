# Depth front end (issue 18): the core stage depth image -> silhouette, deprojection of the torso into 3-D.
target_sources(torso_tracker_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src/core/depth_silhouette.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../src/core/torso_position.cpp)
