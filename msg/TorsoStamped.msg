# The tracked torso of the figure in one input image.
std_msgs/Header header              # the input image's header, unchanged
sensor_msgs/RegionOfInterest box    # torso box in input pixels; width = height = 0 when there is none
float32 confidence                  # probability that box has IoU >= 0.5 with the torso (calibrated);
                                    # the thesis area confidence with tracker_method Thesis
Segment[] segments                  # the figure's segments, largest area first
int32 torso_segment                 # index in segments of the torso's segment, -1 if none
bool has_position                   # true when position and size come from a depth image (issue 18)
geometry_msgs/Point position        # torso centre [m] in the depth image's optical frame (header.frame_id)
geometry_msgs/Vector3 size          # torso box at that depth [m]: x width, y height, z 0
