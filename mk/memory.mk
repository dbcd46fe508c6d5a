# Memory high-water mark after huge frames (issue 19, docs/reliability.md): track_bag and the nodelet in a manager
# each get 100 normal frames, an 8000x3000 and a 3000x8000 frame, then 100 normal ones; their resident memory must
# end at most 2x the steady state. About a minute; a test hook of `make test`, `make memory` alone.
TEST_HOOKS += test-memory
MEMORY_XML := $(BUILD)/test_results/torso_tracker/memory.xml
.PHONY: memory test-memory

memory: build
	@source $(DEVEL)/setup.bash && /usr/bin/python3 $(REPO)/test/ros/memory_high_water.py --work $(BUILD)/memory \
	  --junit $(MEMORY_XML)

test-memory:
	@rm -f $(MEMORY_XML)
	@source $(DEVEL)/setup.bash && timeout 600 /usr/bin/python3 $(REPO)/test/ros/memory_high_water.py \
	  --work $(BUILD)/memory --junit $(MEMORY_XML) || [ -f $(MEMORY_XML) ] || \
	  $(REPO)/scripts/junit_fail.sh $(MEMORY_XML) memory "memory_high_water.py failed before it wrote its results"
