# Accuracy against the synthetic ground truth (scripts/evaluate, docs/evaluation.md).
#   make evaluate   regenerates the standard set, scores the tracker and the baselines, publishes the tables
#                   and plots into docs/evaluation/ and rewrites the accuracy section of README.md.
# In make test: the reduced set (three single-person sequences and a two-person crossing) with floors far
# from the recorded figures (a regression guard, not the goal): pooled mean IoU >= ACCURACY_FLOOR (recorded
# 0.76) and at most MAX_ID_SWITCHES identity switches on the crossing (recorded 0).
TEST_HOOKS += test-accuracy
EVAL_DATA := $(BUILD)/eval_data
ACCURACY_FLOOR ?= 0.60
MAX_ID_SWITCHES ?= 2
ACCURACY_XML := $(BUILD)/test_results/torso_tracker/accuracy.xml
.PHONY: evaluate test-accuracy

evaluate: build
	@source $(DEVEL)/setup.bash && rm -rf $(EVAL_DATA) && \
	  /usr/bin/python3 $(REPO)/scripts/generate_sequences.py --all --no-json --out-dir $(EVAL_DATA) && \
	  $(REPO)/scripts/evaluate --bags $(EVAL_DATA)/*.bag --out $(BUILD)/eval --publish $(REPO)/docs/evaluation \
	    --readme $(REPO)/README.md --command "make evaluate"

test-accuracy:
	@rm -f $(ACCURACY_XML); mkdir -p $(dir $(ACCURACY_XML))
	@source $(DEVEL)/setup.bash && \
	  if $(REPO)/scripts/evaluate --quick --out $(BUILD)/eval_quick --min-iou $(ACCURACY_FLOOR) \
	      --max-id-switches $(MAX_ID_SWITCHES) > $(BUILD)/eval_quick.log 2>&1; then \
	    printf '<?xml version="1.0"?>\n<testsuite name="accuracy" tests="1">\n  <testcase classname="accuracy" name="quick_set_mean_iou_at_least_$(ACCURACY_FLOOR)_and_at_most_$(MAX_ID_SWITCHES)_id_switches"/>\n</testsuite>\n' > $(ACCURACY_XML); \
	    echo "test-accuracy: passed (floor $(ACCURACY_FLOOR), switches <= $(MAX_ID_SWITCHES)); $$(grep -m1 '| all | torso_tracker' $(BUILD)/eval_quick/accuracy.md)"; \
	  else \
	    tail -5 $(BUILD)/eval_quick.log; \
	    $(REPO)/scripts/junit_fail.sh $(ACCURACY_XML) accuracy "quick-set mean IoU below $(ACCURACY_FLOOR), more than $(MAX_ID_SWITCHES) id switches, or evaluate failed: $(BUILD)/eval_quick.log"; \
	  fi
