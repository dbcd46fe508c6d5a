# Reliability rostests (docs/reliability.md): bad input, content, time, parameters, lazy subscription,
# a parameter storm from a second process, subscribe cycles and overload, in a manager with a second nodelet.
# The soak (100,000 frames) is `make soak` (mk/soak.mk), not part of ctest.
if(CATKIN_ENABLE_TESTING)
  add_rostest_gtest(reliability_nodelet test/ros/reliability_input.test test/ros/reliability_nodelet.cpp)
  target_link_libraries(reliability_nodelet torso_tracker_ros ${catkin_LIBRARIES})
  add_dependencies(reliability_nodelet ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
  add_rostest(test/ros/reliability_storm.test DEPENDENCIES reliability_nodelet)
  add_rostest(test/ros/reliability_overload.test DEPENDENCIES reliability_nodelet)
  # It measures queueing and latency under a burst it makes itself: a neighbour test sharing the 2 cores
  # (ctest -j2) once left 54 answers in flight after the burst. Run it alone.
  set_tests_properties(_ctest_${PROJECT_NAME}_rostest_test_ros_reliability_overload.test PROPERTIES RUN_SERIAL TRUE)
  # The silhouette nodelet's storm, overload and load/unload cycles (issue 19); it bursts too: alone.
  add_rostest(test/ros/reliability_silhouette.test DEPENDENCIES torso_tracker_nodelet)
  set_tests_properties(_ctest_${PROJECT_NAME}_rostest_test_ros_reliability_silhouette.test PROPERTIES RUN_SERIAL TRUE)
  # ctest -j starts the tests in descending COST (on a fresh clone there is no cost history, so the file's order):
  # reliability_input waits on the nodelet's error throttle (one a second, 40 encodings: ~110 s, little CPU) and
  # started 14th, as the long pole of make test's ctest; first, it runs beside all the others (issue 17).
  set_tests_properties(_ctest_${PROJECT_NAME}_rostest_test_ros_reliability_input.test PROPERTIES COST 110)
  set_tests_properties(_ctest_${PROJECT_NAME}_rostest_test_ros_reliability_storm.test PROPERTIES COST 20)
endif()
