# `make test` fails when a function in src/ is over 80 lines and not in scripts/long_functions_allowed.txt
# (scripts/long_functions.py, universal-ctags); `make long-functions` lists them all.
TEST_HOOKS += test-function-length
FUNCTION_LENGTH_XML := $(BUILD)/test_results/torso_tracker/rosunit-function_length.xml
.PHONY: long-functions test-function-length

long-functions:
	@/usr/bin/python3 $(REPO)/scripts/long_functions.py

test-function-length:
	@rm -f $(FUNCTION_LENGTH_XML)
	@/usr/bin/python3 $(REPO)/scripts/junit_unittest.py $(FUNCTION_LENGTH_XML) function_length \
	  $(REPO)/test/docs/test_function_length.py > $(BUILD)/test_function_length.log 2>&1 && \
	  echo "test-function-length: no function over 80 lines but the listed ones" || { \
	  echo "test-function-length: FAILED (see $(BUILD)/test_function_length.log)"; tail -30 $(BUILD)/test_function_length.log; \
	  [ -f $(FUNCTION_LENGTH_XML) ] || $(REPO)/scripts/junit_fail.sh $(FUNCTION_LENGTH_XML) function_length "test/docs/test_function_length.py did not run"; }
