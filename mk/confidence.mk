# Calibrated confidence (issue 14): scripts/fit_confidence refits config/confidence_model.yaml from the
# generator's training seeds and checks it on held-out seeds.
#   make fit-confidence   refit (seeds 1-6, 60 frames a sequence), check on 1000-1002, write the model (then
#                         rebuild: the model is compiled in as the default)
# In make test (test-confidence): the frozen model on one held-out seed (1000: 7 motions clean and corrupted,
# one scene, 5 non-person sequences, 40 frames each), with floors well below what was measured: AUROC >=
# CONFIDENCE_AUROC_FLOOR on the clean and on the corrupted pool, ECE <= CONFIDENCE_ECE_CEILING, and the
# nobody-there share (no box or confidence < 0.1 on the non-person sequences) >= NOBODY_FLOOR.
TEST_HOOKS += test-confidence
CONFIDENCE_AUROC_FLOOR ?= 0.75
CONFIDENCE_ECE_CEILING ?= 0.12
NOBODY_FLOOR ?= 0.9
CONFIDENCE_XML := $(BUILD)/test_results/torso_tracker/confidence.xml
.PHONY: fit-confidence test-confidence

fit-confidence: build
	@source $(DEVEL)/setup.bash && /usr/bin/python3 $(REPO)/scripts/fit_confidence --out $(BUILD)/confidence_fit

test-confidence:
	@rm -f $(CONFIDENCE_XML); mkdir -p $(dir $(CONFIDENCE_XML))
	@source $(DEVEL)/setup.bash && \
	  if /usr/bin/python3 $(REPO)/scripts/fit_confidence --check-only --no-thesis --check 1000 --frames 40 \
	      --out $(BUILD)/confidence_quick --min-auroc $(CONFIDENCE_AUROC_FLOOR) \
	      --max-ece $(CONFIDENCE_ECE_CEILING) --min-nobody-ok $(NOBODY_FLOOR) > $(BUILD)/confidence_quick.log 2>&1; then \
	    printf '<?xml version="1.0"?>\n<testsuite name="confidence" tests="1">\n  <testcase classname="confidence" name="held_out_auroc_at_least_$(CONFIDENCE_AUROC_FLOOR)_ece_at_most_$(CONFIDENCE_ECE_CEILING)_nobody_$(NOBODY_FLOOR)"/>\n</testsuite>\n' > $(CONFIDENCE_XML); \
	    echo "test-confidence: passed; $$(grep '^ok:' $(BUILD)/confidence_quick.log | tr '\n' ' ')"; \
	  else \
	    tail -12 $(BUILD)/confidence_quick.log; \
	    $(REPO)/scripts/junit_fail.sh $(CONFIDENCE_XML) confidence "held-out confidence AUROC below $(CONFIDENCE_AUROC_FLOOR), ECE above $(CONFIDENCE_ECE_CEILING), nobody-there share below $(NOBODY_FLOOR), or fit_confidence failed: $(BUILD)/confidence_quick.log"; \
	  fi
