# The core's gtests again, built with AddressSanitizer + UndefinedBehaviorSanitizer in a separate build.
# make test builds it ahead (prebuild-sanitize, at nice 19); the hook waits on its lock.
TEST_HOOKS += test-sanitize
TEST_PREBUILDS += prebuild-sanitize
ASAN_BUILD := $(BUILD)/asan
ASAN_XML := $(BUILD)/test_results/torso_tracker/gtest-test_core_asan.xml
ASAN_LOCK := $(BUILD)/asan.lock
ASAN_CONFIGURE_AND_BUILD := cmake -S $(REPO) -B $(ASAN_BUILD) $(CMAKE_FLAGS) -DCATKIN_DEVEL_PREFIX=$(ASAN_BUILD)/devel \
  -DTORSO_TRACKER_SANITIZE=ON && $(MAKE) -C $(ASAN_BUILD) -j$(JOBS) test_core
.PHONY: test-sanitize prebuild-sanitize

prebuild-sanitize:
	@mkdir -p $(BUILD) && flock $(ASAN_LOCK) bash -c '$(ASAN_CONFIGURE_AND_BUILD)'

test-sanitize:
	@rm -f $(ASAN_XML)
	@( flock $(ASAN_LOCK) bash -c '$(ASAN_CONFIGURE_AND_BUILD)' > $(ASAN_BUILD).log 2>&1 && \
	   ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	   $(ASAN_BUILD)/devel/lib/torso_tracker/test_core --gtest_output=xml:$(ASAN_XML) > $(ASAN_BUILD).test.log 2>&1 && \
	   echo "test-sanitize: core tests pass under ASan+UBSan" ) || { \
	   echo "test-sanitize: FAILED (see $(ASAN_BUILD).log / $(ASAN_BUILD).test.log)"; tail -20 $(ASAN_BUILD).test.log 2>/dev/null; \
	   [ -f $(ASAN_XML) ] && grep -q '<failure' $(ASAN_XML) || \
	   $(REPO)/scripts/junit_fail.sh $(ASAN_XML) sanitize "ASan/UBSan build or run of test_core failed"; }
