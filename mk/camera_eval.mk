# Camera pipeline on real video (issue 15). Part of make evaluate:
#   make evaluate-camera   scores vtest.avi frames 0-299 (opencv-doc) against test/data/vtest_labels.json through
#                          the camera path (track_bag --camera) and the silhouette path, and the generated camera
#                          scenes (walk_across, seeds 1-5 as tuned on, 1000-1004 held out) and the generated
#                          scenes of several people (cross_two, three_people, meet_part: 90 frames, seeds 1-3 tuned
#                          on, 1000-1002 held out; per person mean IoU and id share); publishes
#                          docs/evaluation/camera.md and remakes the
#                          README's camera pictures (docs/images/camera_strip.png, camera.gif).
# Frames 300 and later of vtest.avi are held out: nothing here decodes them.
CAMERA_EVAL := $(BUILD)/eval_camera
CAMERA_EVAL_SCENES := cross_two three_people meet_part
.PHONY: evaluate-camera
evaluate: evaluate-camera

evaluate-camera: build
	@source $(DEVEL)/setup.bash && rm -rf $(CAMERA_EVAL) && mkdir -p $(CAMERA_EVAL) && \
	  $(REPO)/scripts/evaluate_camera video --out $(CAMERA_EVAL) && \
	  $(REPO)/scripts/evaluate_camera scenes --out $(CAMERA_EVAL) --seeds 1 2 3 4 5 && \
	  $(REPO)/scripts/evaluate_camera scenes --out $(CAMERA_EVAL)/held_out --seeds 1000 1001 1002 1003 1004 && \
	  for scene in $(CAMERA_EVAL_SCENES); do \
	    $(REPO)/scripts/evaluate_camera scenes --motion $$scene --frames 90 --out $(CAMERA_EVAL)/$$scene --seeds 1 2 3 && \
	    $(REPO)/scripts/evaluate_camera scenes --motion $$scene --frames 90 --out $(CAMERA_EVAL)/$$scene/held_out \
	      --seeds 1000 1001 1002 || exit 1; done && \
	  { printf '# Camera pipeline: measured by `make evaluate` (scripts/evaluate_camera), %s\n\n' "$$(date -u +%F)"; \
	    printf '## Real video\n\n'; cat $(CAMERA_EVAL)/video.md; \
	    printf '\n## Generated camera scenes (generate_camera_bag.py, 30 lead-in + 60 frames, 320x240)\n\n'; \
	    printf 'Seeds 1-5 (changes were checked on these):\n\n'; cat $(CAMERA_EVAL)/scenes.md; \
	    printf '\nHeld-out seeds 1000-1004:\n\n'; cat $(CAMERA_EVAL)/held_out/scenes.md; \
	    printf '\n## Generated scenes of several people (generate_camera_bag.py --motion SCENE, 30 lead-in + 90 frames)\n\n'; \
	    printf 'Id share: share of the frames a person'"'"'s torso is at least half visible (from the 5th) whose best-matching\n'; \
	    printf 'entry (IoU >= 0.3) is on the person'"'"'s most frequent track id.\n'; \
	    for scene in $(CAMERA_EVAL_SCENES); do printf '\n### %s, seeds 1-3 (tuned on)\n\n' $$scene; cat $(CAMERA_EVAL)/$$scene/scenes.md; \
	      printf '\n### %s, held-out seeds 1000-1002\n\n' $$scene; cat $(CAMERA_EVAL)/$$scene/held_out/scenes.md; done; } \
	    > $(REPO)/docs/evaluation/camera.md && \
	  cp $(CAMERA_EVAL)/video.json $(REPO)/docs/evaluation/camera_video.json && \
	  /usr/bin/python3 $(REPO)/scripts/make_camera_images.py --out $(REPO)/docs/images && \
	  echo "evaluate-camera: docs/evaluation/camera.md"

# make perf: the camera pipeline at 768x576 on one core. track_bag --camera over vtest.avi frames 0-299 pinned to
# CPU 0 (taskset); only the time is kept. Frames 300+ are held out and not decoded here (the whole video's time is
# about 795/300 of this one).
.PHONY: perf-camera
perf: perf-camera
VTEST_AVI ?= /usr/share/doc/opencv-doc/examples/data/vtest.avi
perf-camera: perf-build
	@mkdir -p $(PERF_OUT) && source $(DEVEL)/setup.bash && \
	  /usr/bin/time -f '%e %U %S' -o $(PERF_OUT)/camera.time taskset -c 0 $(PERF_LIB)/track_bag --camera \
	    --input $(VTEST_AVI) --max-frames 300 --output $(PERF_OUT)/camera_timing.bag --fps 10 --quiet > $(PERF_OUT)/camera.log && \
	  rm -f $(PERF_OUT)/camera_timing.bag && \
	  frames=$$(sed -n 's/^  frames in: *//p' $(PERF_OUT)/camera.log) && read wall user sys < $(PERF_OUT)/camera.time && \
	  awk -v n=$$frames -v w=$$wall -v u=$$user -v s=$$sys 'BEGIN { \
	    printf "{\"frames\": %d, \"wall_s\": %.2f, \"cpu_s\": %.2f, \"ms_per_frame_cpu\": %.2f, \"fps_one_core\": %.1f}\n", \
	      n, w, u + s, 1000 * (u + s) / n, n / w }' | tee $(PERF_OUT)/camera.json && \
	  echo "perf-camera: 768x576 camera pipeline on one core (track_bag --camera, decode and bag writing included)"

# In make test (test-camera-video): the camera path on vtest.avi frames 0-299 against the by-eye labels
# (track_bag --camera with config/camera.yaml and the scoring, about 10 s), with floors below what was measured
# (docs/camera_front_end.md, issue 15 seventh round: mean IoU 0.721, IoU >= 0.5 on 95 % = 96 of 101, 0 held
# entries >= 0.1, mean id share 0.99). Before that round (the ROI floor / ceil of the box, half a pixel left and a
# pixel wider than it; torso_top 0.17) it measured 0.700 and fails the mean IoU floor; with the ROI fixed but
# torso_top 0.17 0.706 fails it too. Without box_median_frames (config/camera.yaml) it measures 0.714 / 92 % and
# fails both box floors; without the front end's vertical opening (open_vertical 0) 0.717 / 94 %: the success
# floor; the silhouette defaults without config/camera.yaml (no early publishing, the anatomical box) 0.626 / 88 %
# fail both; without the colours (appearance_weight 0) the mean id share is 0.94 and fails its floor.
# Then identities on a generated scene of two people crossing (cross_two, training seed 2, 30 + 90 frames; the bag is
# generated once into the build folder, about 20 s): mean id share 0.95 measured, 0.53 without the colours.
TEST_HOOKS += test-camera-video
CAMERA_VIDEO_IOU_FLOOR ?= 0.715
CAMERA_VIDEO_SUCCESS_FLOOR ?= 0.95
CAMERA_VIDEO_ID_SHARE_FLOOR ?= 0.97
CAMERA_SCENE_ID_SHARE_FLOOR ?= 0.85
CAMERA_VIDEO_XML := $(BUILD)/test_results/torso_tracker/camera_video.xml
.PHONY: test-camera-video
test-camera-video:
	@rm -f $(CAMERA_VIDEO_XML); mkdir -p $(dir $(CAMERA_VIDEO_XML))
	@source $(DEVEL)/setup.bash && \
	  if $(REPO)/scripts/evaluate_camera video --camera-only --out $(BUILD)/camera_video_quick \
	      --min-mean-iou $(CAMERA_VIDEO_IOU_FLOOR) --min-success $(CAMERA_VIDEO_SUCCESS_FLOOR) --max-held-ghosts 0 \
	      --min-id-share $(CAMERA_VIDEO_ID_SHARE_FLOOR) > $(BUILD)/camera_video_quick.log 2>&1 && \
	    $(REPO)/scripts/evaluate_camera scenes --motion cross_two --frames 90 --seeds 2 --out $(BUILD)/camera_scene_quick \
	      --min-id-share $(CAMERA_SCENE_ID_SHARE_FLOOR) >> $(BUILD)/camera_video_quick.log 2>&1; then \
	    printf '<?xml version="1.0"?>\n<testsuite name="camera_video" tests="1">\n  <testcase classname="camera_video" name="vtest_0_299_mean_iou_at_least_$(CAMERA_VIDEO_IOU_FLOOR)_success_$(CAMERA_VIDEO_SUCCESS_FLOOR)_no_held_ghosts_id_share_$(CAMERA_VIDEO_ID_SHARE_FLOOR)_crossing_scene_id_share_$(CAMERA_SCENE_ID_SHARE_FLOOR)"/>\n</testsuite>\n' > $(CAMERA_VIDEO_XML); \
	    echo "test-camera-video: passed; $$(grep '^floors:' $(BUILD)/camera_video_quick.log | paste -sd ';')"; \
	  else \
	    tail -8 $(BUILD)/camera_video_quick.log; \
	    $(REPO)/scripts/junit_fail.sh $(CAMERA_VIDEO_XML) camera_video "vtest.avi 0-299 camera path below mean IoU $(CAMERA_VIDEO_IOU_FLOOR), IoU >= 0.5 share $(CAMERA_VIDEO_SUCCESS_FLOOR) or id share $(CAMERA_VIDEO_ID_SHARE_FLOOR), held entries >= 0.1, the crossing scene below id share $(CAMERA_SCENE_ID_SHARE_FLOOR), or the run failed: $(BUILD)/camera_video_quick.log"; \
	  fi
