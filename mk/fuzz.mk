# libFuzzer harnesses (fuzz/): a 30 s run of each, two at a time (the other hooks run one after another), is part
# of `make test` (issue 17: seven harnesses one at a time were 3.5 of its minutes); `make fuzz` runs each for FUZZ_SECONDS
# (default 600), two at a time (one a core): 6 harnesses in ~30 min, >= 10^6 inputs in total (docs/reliability.md).
TEST_HOOKS += test-fuzz
FUZZ_XML := $(BUILD)/test_results/torso_tracker/fuzz.xml
.PHONY: fuzz test-fuzz

fuzz: deps
	FUZZ_BUILD=$(BUILD)/fuzz FUZZ_SECONDS=$(or $(FUZZ_SECONDS),600) FUZZ_PARALLEL=$(or $(FUZZ_PARALLEL),2) $(REPO)/fuzz/run.sh

test-fuzz:
	@rm -f $(FUZZ_XML)
	@FUZZ_BUILD=$(BUILD)/fuzz FUZZ_SECONDS=30 FUZZ_PARALLEL=2 $(REPO)/fuzz/run.sh $(FUZZ_XML) || [ -f $(FUZZ_XML) ] || \
	  $(REPO)/scripts/junit_fail.sh $(FUZZ_XML) fuzz "fuzz/run.sh failed before it ran the harnesses"
