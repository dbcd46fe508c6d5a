# Depth front end and the torso in 3-D (issue 18; scripts/evaluate_depth, scripts/torso_eval/depth.py).
#   make evaluate-depth   held-out seeds 1000-1013 (and, with DEPTH_SET=training, the tuning seeds 1-10):
#                         median / 95th percentile 3-D torso-centre error at 1.5-5 m, torso box IoU from
#                         depth-made beside perfect silhouettes.
#   make bench-depth      the depth front end's time a frame at 320x240 and 640x480 (16UC1 and 32FC1) against
#                         the 0.5 ms target at 640x480 (bench/bench_depth.cpp; printed, not asserted).
#   make perf-latency-depth   the nodelet pipeline depth -> depth_silhouette -> torso_tracker -> torso_position
#                         in one process (latency_probe --depth) at 30 Hz, 320x240 and 640x480: p50/p99 of
#                         publish -> torso and -> torso_3d, into $(PERF_OUT)/latency_depth_<size>/.
# In make test: three held-out seeds, 60 frames each, with floors far from the recorded figures (a
# regression guard, not the targets). Recorded (seeds 1000-1002, 60 frames, cluster_width 0.15):
# median 3.4 cm, p95 15.6 cm, box IoU 0.687 depth vs 0.736 perfect silhouettes (gap 0.049); session 8
# (torso_bottom 0.48, config/depth.yaml): median 3.4 cm, p95 15.9 cm, 0.736 vs 0.756 (gap 0.020; without
# config/depth.yaml 0.056, so the gap floor 0.04 fails when track_bag --depth-topic loses its depth box). The full
# held-out set: README, "Depth cameras".
TEST_HOOKS += test-depth-accuracy test-rviz-config
RVIZ_XML := $(BUILD)/test_results/torso_tracker/rosunit-rviz_config.xml
DEPTH_SET ?= held-out
DEPTH_MAX_MEDIAN_CM ?= 10
DEPTH_MAX_P95_CM ?= 40
DEPTH_MAX_IOU_GAP ?= 0.04
DEPTH_XML := $(BUILD)/test_results/torso_tracker/depth_accuracy.xml
.PHONY: evaluate-depth test-depth-accuracy bench-depth test-rviz-config perf-latency-depth

perf-latency-depth: perf-build
	$(REPO)/scripts/perf/run_latency.sh $(PERF_LIB)/latency_probe $(PERF_OUT)/latency_depth_320x240 "30" \
	  $(PERF_SECONDS) $(DEVEL) --depth
	$(REPO)/scripts/perf/run_latency.sh $(PERF_LIB)/latency_probe $(PERF_OUT)/latency_depth_640x480 "30" \
	  $(PERF_SECONDS) $(DEVEL) "--depth --width 640 --height 480"

# rviz/torso_tracker.rviz parses (rviz ignores a file it cannot read without a word) and shows the markers.
test-rviz-config:
	@rm -f $(RVIZ_XML); mkdir -p $(dir $(RVIZ_XML))
	@/usr/bin/python3 $(REPO)/scripts/junit_unittest.py $(RVIZ_XML) rviz_config $(REPO)/test/docs/test_rviz_config.py \
	  > $(BUILD)/test_rviz_config.log 2>&1 && echo "test-rviz-config: passed" || { \
	  echo "test-rviz-config: FAILED (see $(BUILD)/test_rviz_config.log)"; tail -30 $(BUILD)/test_rviz_config.log; \
	  [ -f $(RVIZ_XML) ] || $(REPO)/scripts/junit_fail.sh $(RVIZ_XML) rviz_config "test/docs/test_rviz_config.py did not run"; }

bench-depth: build
	$(MAKE) -C $(BUILD) -j$(JOBS) bench_depth
	@echo "load before: $$(cut -d' ' -f1-3 /proc/loadavg)"
	$(DEVEL)/lib/torso_tracker/bench_depth
	@echo "load after: $$(cut -d' ' -f1-3 /proc/loadavg)"

evaluate-depth: build
	@source $(DEVEL)/setup.bash && rm -rf $(BUILD)/eval_depth && \
	  $(REPO)/scripts/evaluate_depth --set $(DEPTH_SET) --out $(BUILD)/eval_depth \
	    --track-bag $(DEVEL)/lib/torso_tracker/track_bag

test-depth-accuracy:
	@rm -f $(DEPTH_XML); mkdir -p $(dir $(DEPTH_XML))
	@source $(DEVEL)/setup.bash && \
	  if $(REPO)/scripts/evaluate_depth --seeds 1000 1001 1002 --frames 60 --out $(BUILD)/eval_depth_quick \
	      --track-bag $(DEVEL)/lib/torso_tracker/track_bag --max-median-cm $(DEPTH_MAX_MEDIAN_CM) \
	      --max-p95-cm $(DEPTH_MAX_P95_CM) --max-iou-gap $(DEPTH_MAX_IOU_GAP) > $(BUILD)/eval_depth_quick.log 2>&1; then \
	    printf '<?xml version="1.0"?>\n<testsuite name="depth_accuracy" tests="1">\n  <testcase classname="depth_accuracy" name="held_out_3d_median_at_most_$(DEPTH_MAX_MEDIAN_CM)_cm_p95_at_most_$(DEPTH_MAX_P95_CM)_cm_iou_gap_at_most_$(DEPTH_MAX_IOU_GAP)"/>\n</testsuite>\n' > $(DEPTH_XML); \
	    echo "test-depth-accuracy: passed; $$(grep -E 'median|IoU' $(BUILD)/eval_depth_quick.log | tr '\n' ' ')"; \
	  else \
	    tail -8 $(BUILD)/eval_depth_quick.log; \
	    $(REPO)/scripts/junit_fail.sh $(DEPTH_XML) depth_accuracy "3-D torso error or depth IoU gap beyond the floors (median $(DEPTH_MAX_MEDIAN_CM) cm, p95 $(DEPTH_MAX_P95_CM) cm, gap $(DEPTH_MAX_IOU_GAP)), or evaluate_depth failed: $(BUILD)/eval_depth_quick.log"; \
	  fi
