# Parameter docs: docs/parameters.md, config/default.yaml and the README section between <!-- params:begin/end --> are generated
# from cfg/TorsoTracker.cfg by scripts/gen_param_docs.py; `make docs` regenerates them, `make test` fails
# while they are out of date.
TEST_HOOKS += test-docs
DOCS_XML := $(BUILD)/test_results/torso_tracker/rosunit-param_docs.xml
.PHONY: docs test-docs

docs:
	/usr/bin/python3 $(REPO)/scripts/gen_param_docs.py

test-docs:
	@rm -f $(DOCS_XML)
	@/usr/bin/python3 $(REPO)/scripts/junit_unittest.py $(DOCS_XML) param_docs $(REPO)/test/docs/test_param_docs.py \
	  > $(BUILD)/test_docs.log 2>&1 && echo "test-docs: parameter docs are up to date" || { \
	  echo "test-docs: FAILED (see $(BUILD)/test_docs.log)"; tail -30 $(BUILD)/test_docs.log; \
	  [ -f $(DOCS_XML) ] || $(REPO)/scripts/junit_fail.sh $(DOCS_XML) param_docs "test/docs/test_param_docs.py did not run"; }
