# Tests of the evaluation tooling (test/eval: generator, metrics, bag round trip, scripts/evaluate end to
# end with the stand-in tracker test/eval/fake_track_bag.py). They import the built torso_tracker
# messages, so they run inside the devel space; about half a minute.
TEST_HOOKS += test-eval
EVAL_TESTS_XML := $(BUILD)/test_results/torso_tracker/rosunit-eval_tools.xml
EVAL_TESTS_LOG := $(BUILD)/test_eval.log
.PHONY: test-eval

# Without the devel space (or when the runner dies) the tests never write their XML: junit_fail.sh
# writes one failed case instead, so the summariser still counts the step.
test-eval:
	@rm -f $(EVAL_TESTS_XML); mkdir -p $(dir $(EVAL_TESTS_XML))
	@if { source $(DEVEL)/setup.bash && /usr/bin/python3 $(REPO)/scripts/junit_unittest.py $(EVAL_TESTS_XML) eval_tools \
	      $(REPO)/test/eval/test_*.py; } > $(EVAL_TESTS_LOG) 2>&1; then \
	  echo "test-eval: $$(tail -n 1 $(EVAL_TESTS_LOG))"; \
	else \
	  echo "test-eval: FAILED (see $(EVAL_TESTS_LOG))"; tail -n 30 $(EVAL_TESTS_LOG); \
	  [ -f $(EVAL_TESTS_XML) ] || $(REPO)/scripts/junit_fail.sh $(EVAL_TESTS_XML) eval_tools \
	    "test/eval did not run: $(EVAL_TESTS_LOG)"; \
	fi
