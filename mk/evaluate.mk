# Accuracy against the synthetic ground truth (scripts/evaluate, docs/evaluation.md).
#   make evaluate   regenerates the standard set, scores the tracker (default and thesis variant) and the
#                   baselines, publishes the tables and plots into docs/evaluation/ and rewrites the accuracy
#                   section of README.md.
# In make test: the reduced set (three single-person sequences and a two-person crossing) with floors far
# from the recorded figures (a regression guard, not the goal): pooled mean IoU >= ACCURACY_FLOOR (recorded
# 0.76), at most MAX_ID_SWITCHES identity switches on the crossing (recorded 0), and the body-part scores
# in pixels of the default variant (docs/evaluation.md, "Body parts in pixels"): segment purity >=
# PURITY_FLOOR, share of frames with the torso isolated >= TORSO_ISOLATED_FLOOR, label accuracy >=
# LABEL_ACCURACY_FLOOR. Quick set recorded with the torso carved along its box (torso_carving.hpp): purity
# 0.812, torso isolated 0.80, label accuracy 0.854 (0.781, 0.61, 0.832 with the cut on the box itself); with the Narrowing segmentation alone 0.722, 0.35, 0.758
# (so the floors fail without the carving), and before it (48e7de3) 0.679, 0.133, 0.446; they also fail when no part score comes out at all (no /parts_ground_truth in
# the generated bags, or no /torso from track_bag).
TEST_HOOKS += test-accuracy
EVAL_DATA := $(BUILD)/eval_data
ACCURACY_FLOOR ?= 0.60
MAX_ID_SWITCHES ?= 2
PURITY_FLOOR ?= 0.77
TORSO_ISOLATED_FLOOR ?= 0.6
LABEL_ACCURACY_FLOOR ?= 0.81
ACCURACY_XML := $(BUILD)/test_results/torso_tracker/accuracy.xml
.PHONY: evaluate test-accuracy

evaluate: build
	@source $(DEVEL)/setup.bash && rm -rf $(EVAL_DATA) && \
	  /usr/bin/python3 $(REPO)/scripts/generate_sequences.py --all --no-json --out-dir $(EVAL_DATA) && \
	  $(REPO)/scripts/evaluate --bags $(EVAL_DATA)/*.bag --out $(BUILD)/eval --publish $(REPO)/docs/evaluation \
	    --variants default,thesis --readme $(REPO)/README.md --command "make evaluate"

test-accuracy:
	@rm -f $(ACCURACY_XML); mkdir -p $(dir $(ACCURACY_XML))
	@source $(DEVEL)/setup.bash && \
	  if $(REPO)/scripts/evaluate --quick --out $(BUILD)/eval_quick --min-iou $(ACCURACY_FLOOR) \
	      --max-id-switches $(MAX_ID_SWITCHES) --min-purity $(PURITY_FLOOR) \
	      --min-torso-isolated $(TORSO_ISOLATED_FLOOR) --min-label-accuracy $(LABEL_ACCURACY_FLOOR) \
	      > $(BUILD)/eval_quick.log 2>&1; then \
	    printf '<?xml version="1.0"?>\n<testsuite name="accuracy" tests="1">\n  <testcase classname="accuracy" name="quick_set_mean_iou_at_least_$(ACCURACY_FLOOR)_at_most_$(MAX_ID_SWITCHES)_id_switches_purity_$(PURITY_FLOOR)_torso_isolated_$(TORSO_ISOLATED_FLOOR)_label_accuracy_$(LABEL_ACCURACY_FLOOR)"/>\n</testsuite>\n' > $(ACCURACY_XML); \
	    echo "test-accuracy: passed (floor $(ACCURACY_FLOOR), switches <= $(MAX_ID_SWITCHES), parts: purity >= $(PURITY_FLOOR), torso isolated >= $(TORSO_ISOLATED_FLOOR), label accuracy >= $(LABEL_ACCURACY_FLOOR)); $$(grep -m1 '| all | torso_tracker' $(BUILD)/eval_quick/accuracy.md); $$(grep '^ok: pooled' $(BUILD)/eval_quick.log | tr '\n' ' ')"; \
	  else \
	    tail -8 $(BUILD)/eval_quick.log; \
	    $(REPO)/scripts/junit_fail.sh $(ACCURACY_XML) accuracy "quick-set mean IoU below $(ACCURACY_FLOOR), more than $(MAX_ID_SWITCHES) id switches, part scores below their floors (purity $(PURITY_FLOOR), torso isolated $(TORSO_ISOLATED_FLOOR), label accuracy $(LABEL_ACCURACY_FLOOR)), or evaluate failed: $(BUILD)/eval_quick.log"; \
	  fi
