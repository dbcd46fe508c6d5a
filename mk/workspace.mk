# `make test-workspace`: the package in a fresh catkin workspace (catkin_make, catkin_make run_tests,
# catkin_test_results) on the first try, from the committed HEAD (scripts/test_workspace.sh; TESTS=... for a
# subset of run_tests_* targets). A build of its own: not part of `make test`.
.PHONY: test-workspace
test-workspace:
	@JOBS=$(JOBS) TESTS="$(TESTS)" $(REPO)/scripts/test_workspace.sh
