# Install rules beyond the ones in CMakeLists.txt, so the package works from an install space
# (checked by scripts/test_install.sh, `make test-install`):
#  * scripts/evaluate and scripts/generate_sequences.py import their package torso_eval from the folder they
#    are in, so it is installed next to them in lib/torso_tracker/.
# msg files (add_message_files), generated messages, package.xml and the dynamic_reconfigure modules are
# installed by catkin itself.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/torso_eval)
  install(DIRECTORY scripts/torso_eval DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
    FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
endif()
