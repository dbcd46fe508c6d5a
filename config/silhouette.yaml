# Parameters of the camera front end torso_tracker/silhouette (see cfg/Silhouette.cfg).
method: 0             # 0 = MOG2, 1 = KNN
history: 300          # frames in the background model
var_threshold: 16.0   # MOG2 squared Mahalanobis distance
dist2_threshold: 400.0  # KNN squared distance
remove_shadows: true
shadow_threshold: 0.5
learning_rate: 0.002  # time constant 500 frames; -1 = automatic (1/n: absorbs a figure that stands still)
open_size: 3
close_size: 7
open_vertical: 9      # vertical-line opening: drops a barrier tape's band (vtest A-F 0.666 -> 0.688)
init_frames: 20        # first background: per-pixel median of 20 frames ...
init_stride: 5         # ... one every 5 frames (track_bag --camera samples the whole input instead)
hold_still_frames: 100  # people who stop stay foreground this long (3.3 s at 30 Hz) before the model may learn them
model_width: 384      # wider images are modelled at this width (768x576: 4x faster); the silhouette has the input size
queue_size: 1         # read once: input queue
lazy: true            # read once: subscribe the camera only while an output has a subscriber
