# Soak (docs/reliability.md): SOAK_FRAMES frames (default 100,000) through track_bag and through the nodelet
# in a manager: the counts add up (every frame processed or counted as dropped), RSS stays flat; plus
# LeakSanitizer (preloaded) on track_bag over SOAK_LSAN_FRAMES frames and on the nodelet manager. `make soak` is not part of `make test`;
# the test hook test-soak runs a 2,000-frame version (about a minute).
TEST_HOOKS += test-soak
SOAK_FRAMES ?= 100000
SOAK_LSAN_FRAMES ?= 5000
SOAK_WORK ?= $(BUILD)/soak
SOAK_XML := $(BUILD)/test_results/torso_tracker/soak.xml
SOAK_SHORT_XML := $(BUILD)/test_results/torso_tracker/soak_short.xml
.PHONY: soak test-soak

soak: build
	@source $(DEVEL)/setup.bash && /usr/bin/python3 $(REPO)/test/ros/reliability_soak.py --frames $(SOAK_FRAMES) \
	  --lsan-frames $(SOAK_LSAN_FRAMES) --work $(SOAK_WORK) --junit $(SOAK_XML)

test-soak:
	@rm -f $(SOAK_SHORT_XML)
	@source $(DEVEL)/setup.bash && timeout 300 /usr/bin/python3 $(REPO)/test/ros/reliability_soak.py --frames 2000 \
	  --lsan-frames 2000 --work $(SOAK_WORK)-short --junit $(SOAK_SHORT_XML) || [ -f $(SOAK_SHORT_XML) ] || \
	  $(REPO)/scripts/junit_fail.sh $(SOAK_SHORT_XML) soak "reliability_soak.py failed before it wrote its results"
