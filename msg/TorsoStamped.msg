# The tracked torso of the figure in one input image.
std_msgs/Header header              # the input image's header, unchanged
sensor_msgs/RegionOfInterest box    # torso box in input pixels; width = height = 0 when there is none
float32 confidence                  # probability that box has IoU >= 0.5 with the torso (calibrated);
                                    # the thesis area confidence with tracker_method Thesis
Segment[] segments                  # the figure's segments, largest area first
int32 torso_segment                 # index in segments of the torso's segment, -1 if none
