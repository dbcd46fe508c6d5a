# Install space. `make install PREFIX=<dir>` configures build/ with CMAKE_INSTALL_PREFIX=<dir> and runs its
# install target (then: source <dir>/setup.bash). `make test` runs test-install: a build of its own in
# build/.install-test (dot-named, so roslaunch does not see its launch files), installed into build/.install-test/prefix and checked from a clean environment
# (scripts/test_install.sh; JUnit in test_results).
TEST_HOOKS += test-install
INSTALL_XML := $(BUILD)/test_results/torso_tracker/install.xml
.PHONY: install test-install

install: build
	@[ -n "$(PREFIX)" ] || { echo "usage: make install PREFIX=<dir>"; exit 2; }
	cmake $(BUILD) -DCMAKE_INSTALL_PREFIX=$(abspath $(PREFIX)) > /dev/null
	cmake --build $(BUILD) --target install -- -j$(JOBS)
	@echo "install: done; use it with: source $(abspath $(PREFIX))/setup.bash"

test-install:
	@rm -f $(INSTALL_XML)
	@JOBS=$(JOBS) $(REPO)/scripts/test_install.sh $(INSTALL_XML) $(BUILD)/.install-test || [ -f $(INSTALL_XML) ] || \
	  $(REPO)/scripts/junit_fail.sh $(INSTALL_XML) install "scripts/test_install.sh failed before its checks"
