# libFuzzer harnesses (fuzz/): a 30 s run of each is part of `make test`; `make fuzz` runs each for FUZZ_SECONDS
# (default 600), two at a time (one a core): 6 harnesses in ~30 min, >= 10^6 inputs in total (docs/reliability.md).
# make test runs the hooks JOBS at a time, test-fuzz first, so its harnesses run one at a time beside the others (one
# core each, as before); the harnesses are built ahead (prebuild-fuzz, FUZZ_BUILD_ONLY) at nice 19.
TEST_HOOKS += test-fuzz
TEST_HOOKS_FIRST += test-fuzz
TEST_PREBUILDS += prebuild-fuzz
TEST_FUZZ_PARALLEL ?= 1
FUZZ_XML := $(BUILD)/test_results/torso_tracker/fuzz.xml
FUZZ_LOCK := $(BUILD)/fuzz.lock
.PHONY: fuzz test-fuzz prebuild-fuzz

fuzz: deps
	FUZZ_BUILD=$(BUILD)/fuzz FUZZ_SECONDS=$(or $(FUZZ_SECONDS),600) FUZZ_PARALLEL=$(or $(FUZZ_PARALLEL),2) $(REPO)/fuzz/run.sh

prebuild-fuzz:
	@mkdir -p $(BUILD) && flock $(FUZZ_LOCK) env FUZZ_BUILD=$(BUILD)/fuzz FUZZ_BUILD_ONLY=1 JOBS=$(JOBS) $(REPO)/fuzz/run.sh

test-fuzz:
	@rm -f $(FUZZ_XML)
	@flock $(FUZZ_LOCK) env FUZZ_BUILD=$(BUILD)/fuzz FUZZ_SECONDS=30 FUZZ_PARALLEL=$(TEST_FUZZ_PARALLEL) JOBS=$(JOBS) \
	  $(REPO)/fuzz/run.sh $(FUZZ_XML) || [ -f $(FUZZ_XML) ] || \
	  $(REPO)/scripts/junit_fail.sh $(FUZZ_XML) fuzz "fuzz/run.sh failed before it ran the harnesses"
