# torso_tracker: `make demo` runs the demo, `make test` runs every test. Both install missing Debian packages.
# Plain cmake on the repo root (the repo is the catkin package) into build/; devel space .devel/.
SHELL := /bin/bash
.SHELLFLAGS := -eo pipefail -c
# Debian's ROS needs /usr/bin/python3: a pyenv or venv python3 first on PATH breaks catkin and rosrun.
export PATH := /usr/sbin:/usr/bin:/sbin:/bin
REPO := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
BUILD ?= $(REPO)/build
JOBS ?= 2
# The devel space must not be below <repo>/build/: rosrun skips every path matching <pkgdir>/build/.
# A dot-named folder is also skipped by roslaunch's resource search; build/devel/setup.* forward to it.
DEVEL ?= $(REPO)/.devel
export ROS_HOME ?= $(BUILD)/ros_home
CMAKE_FLAGS := -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DCATKIN_DEVEL_PREFIX=$(DEVEL)

.PHONY: all deps build tests test demo bench clean help
all: build

help:
	@echo "make deps    install the Debian packages (idempotent)"
	@echo "make build   build into build/ (then: source build/devel/setup.bash)"
	@echo "make test    deps + build + every test; last line 'N passed, N failed'"
	@echo "make demo    deps + build + play rosbag/demo.bag through the nodelet (RVIZ=1 opens rviz)"
	@echo "make bench   build and run bench_pipeline, then print its table (make bench-readme: into README.md)"

deps:
	@$(REPO)/scripts/install_deps.sh

# Configured once: CMakeLists.txt makes the devel Python folder before catkin writes setup_cached.sh.
build: deps
	@mkdir -p $(ROS_HOME)
	cmake -S $(REPO) -B $(BUILD) $(CMAKE_FLAGS)
	$(MAKE) -C $(BUILD) -j$(JOBS)
	@mkdir -p $(BUILD)/devel
	@for sh in bash sh zsh; do \
	  printf '# Forwards to the devel space (see DEVEL in the Makefile).\n. "%s/setup.%s"\n' "$(DEVEL)" $$sh \
	    > $(BUILD)/devel/setup.$$sh; done
	@echo "build: done; use it with: source $(BUILD)/devel/setup.bash"

tests: build
	$(MAKE) -C $(BUILD) -j$(JOBS) tests

# ctest's exit status and count are per file; the summariser counts the cases and decides.
# make test's time (issue 17): once the package is built, the builds the hooks need (TEST_PREBUILDS: the fuzz
# harnesses, the install build, the ASan build) run one after another in the background at nice 19 (they take
# the CPU the test compiles and ctest's mostly sleeping rostests leave; back to nice 0 once ctest is done, where
# permitted). A hook takes its build's lock (flock), so it waits for its prebuild and finds its build up to date,
# or builds the rest itself (a failed build still fails the hook). The hooks then run JOBS at a time,
# TEST_HOOKS_FIRST (the longest) first; --output-sync prints each hook's lines together.
PREBUILD_PID := $(BUILD)/prebuild.pid
test: build
	@rm -rf $(BUILD)/test_results $(PREBUILD_PID)
	@if [ -n "$(strip $(TEST_PREBUILDS))" ]; then echo "test: prebuilding $(TEST_PREBUILDS) at nice 19 (log: $(BUILD)/prebuild.log)"; \
	  nice -n 19 $(MAKE) --no-print-directory -k $(TEST_PREBUILDS) > $(BUILD)/prebuild.log 2>&1 & echo $$! > $(PREBUILD_PID); fi
	$(MAKE) -C $(BUILD) -j$(JOBS) tests
	@source $(DEVEL)/setup.bash && cd $(BUILD) && \
	  rc=0; ctest -j$(JOBS) --output-on-failure --timeout 600 > $(BUILD)/ctest.log 2>&1 || rc=$$?; \
	  tail -n 60 $(BUILD)/ctest.log; echo "(full ctest output: $(BUILD)/ctest.log, ctest exit $$rc)"
	@tree() { echo $$1; for c in $$(pgrep -P $$1); do tree $$c; done; }; \
	  pid=$$(cat $(PREBUILD_PID) 2>/dev/null) && grep -qa prebuild /proc/$$pid/cmdline 2>/dev/null && \
	  renice -n 0 -p $$(tree $$pid) > /dev/null 2>&1 || true
	@if [ -n "$(strip $(TEST_HOOKS))" ]; then $(MAKE) --no-print-directory -k -j$(JOBS) --output-sync=target \
	  $(filter $(TEST_HOOKS_FIRST),$(TEST_HOOKS)) $(filter-out $(TEST_HOOKS_FIRST),$(TEST_HOOKS)) || true; fi
	@/usr/bin/python3 $(REPO)/scripts/ci_summarize.py $(BUILD)/test_results

demo: build
	@RVIZ=$(RVIZ) BUILD=$(BUILD) $(REPO)/scripts/demo.sh

bench: build
	@if grep -q '^bench_pipeline:' $(BUILD)/Makefile 2>/dev/null; then \
	  $(MAKE) -C $(BUILD) -j$(JOBS) bench_pipeline && \
	  $(DEVEL)/lib/torso_tracker/bench_pipeline --benchmark_out=$(BUILD)/bench.json --benchmark_out_format=json && \
	  cut -d' ' -f1-3 /proc/loadavg | tr ' ' ',' | sed 's/,/, /g' > $(BUILD)/bench.load && \
	  echo && /usr/bin/python3 $(REPO)/scripts/perf/bench_table.py $(BUILD)/bench.json --load-after "$$(cat $(BUILD)/bench.load)"; \
	else echo "bench: no bench_pipeline target (bench/bench_pipeline.cpp or libbenchmark-dev missing)"; exit 1; fi

clean:
	rm -rf $(BUILD) $(DEVEL)

# Feature modules: each mk/*.mk may add targets, and test steps to TEST_HOOKS. A hook writes JUnit XML
# under $(BUILD)/test_results/ so the summariser counts its cases (and their failures).
TEST_HOOKS :=
TEST_HOOKS_FIRST :=
TEST_PREBUILDS :=
-include $(sort $(wildcard $(REPO)/mk/*.mk))
