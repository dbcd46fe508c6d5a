# Performance measurements (issue 6). Numbers are printed and written under $(PERF_OUT); nothing asserted.
#   make bench   Google Benchmark: per stage, end to end and the floor at four sizes, time vs samples
#   make perf    ROS level: nodelet latency (30 Hz .. overload, with/without debug_image), track_bag fps
#                and RSS over 100,000 frames; then the tables and plots of make bench
PERF_OUT ?= $(BUILD)/perf
PERF_SOAK_FRAMES ?= 100000
PERF_SECONDS ?= 10
PERF_RATES ?= 30 100 300 1000 3000
PERF_LIB := $(DEVEL)/lib/torso_tracker
.PHONY: perf perf-build perf-bench perf-latency perf-track-bag bench-readme

# The README's performance table (between <!-- perf:begin/end -->) from a fresh make bench.
bench-readme: bench
	/usr/bin/python3 $(REPO)/scripts/perf/bench_table.py $(BUILD)/bench.json --load-after "$$(cat $(BUILD)/bench.load)" \
	  --readme $(REPO)/README.md

perf-build: build
	$(MAKE) -C $(BUILD) -j$(JOBS) bench_pipeline latency_probe track_bag torso_tracker_nodelet

perf-bench: perf-build
	@mkdir -p $(PERF_OUT)
	$(PERF_LIB)/bench_pipeline --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
	  --benchmark_out=$(PERF_OUT)/bench.json --benchmark_out_format=json
	/usr/bin/python3 $(REPO)/scripts/perf/bench_report.py $(PERF_OUT)/bench.json --out $(PERF_OUT)

# Own roscore on a free port; each run: the nodelet and the frame source in one process (latency_probe).
perf-latency: perf-build
	@mkdir -p $(PERF_OUT)/latency
	$(REPO)/scripts/perf/run_latency.sh $(PERF_LIB)/latency_probe $(PERF_OUT)/latency "$(PERF_RATES)" $(PERF_SECONDS) $(DEVEL)

perf-track-bag: perf-build
	@mkdir -p $(PERF_OUT)/soak
	@source $(DEVEL)/setup.bash && \
	  [ -f $(PERF_OUT)/soak/short.bag ] || /usr/bin/python3 $(REPO)/scripts/generate_sequences.py --motion walk_across \
	    --frames 300 --corrupt light --name short --out-dir $(PERF_OUT)/soak --no-json > /dev/null && \
	  [ -f $(PERF_OUT)/soak/loop.bag ] || /usr/bin/python3 $(REPO)/scripts/perf/loop_bag.py --input $(PERF_OUT)/soak/short.bag \
	    --output $(PERF_OUT)/soak/loop.bag --frames $(PERF_SOAK_FRAMES) && \
	  /usr/bin/python3 $(REPO)/scripts/perf/rss_track_bag.py --json $(PERF_OUT)/soak/rss.json -- \
	    $(PERF_LIB)/track_bag --input $(PERF_OUT)/soak/loop.bag --output $(PERF_OUT)/soak/out.bag

perf: perf-bench perf-latency perf-track-bag
	@echo "perf: results in $(PERF_OUT) (bench_table.md, latency/*.json, soak/rss.json, *.png)"
