# Install space. `make install PREFIX=<dir>` configures build/ with CMAKE_INSTALL_PREFIX=<dir> and runs its
# install target (then: source <dir>/setup.bash). `make test` runs test-install: a build of its own in
# build/.install-test (dot-named, so roslaunch does not see its launch files), installed into build/.install-test/prefix and checked from a clean environment
# (scripts/test_install.sh; JUnit in test_results).
# make test builds build/.install-test ahead (prebuild-install, at nice 19); the hook waits on its lock.
TEST_HOOKS += test-install
TEST_PREBUILDS += prebuild-install
INSTALL_XML := $(BUILD)/test_results/torso_tracker/install.xml
INSTALL_LOCK := $(BUILD)/install-test.lock
.PHONY: install test-install prebuild-install

install: build
	@[ -n "$(PREFIX)" ] || { echo "usage: make install PREFIX=<dir>"; exit 2; }
	cmake $(BUILD) -DCMAKE_INSTALL_PREFIX=$(abspath $(PREFIX)) > /dev/null
	cmake --build $(BUILD) --target install -- -j$(JOBS)
	@echo "install: done; use it with: source $(abspath $(PREFIX))/setup.bash"

prebuild-install:
	@mkdir -p $(BUILD) && flock $(INSTALL_LOCK) env JOBS=$(JOBS) $(REPO)/scripts/test_install.sh --build-only $(BUILD)/.install-test

test-install:
	@rm -f $(INSTALL_XML)
	@flock $(INSTALL_LOCK) env JOBS=$(JOBS) $(REPO)/scripts/test_install.sh $(INSTALL_XML) $(BUILD)/.install-test || [ -f $(INSTALL_XML) ] || \
	  $(REPO)/scripts/junit_fail.sh $(INSTALL_XML) install "scripts/test_install.sh failed before its checks"
