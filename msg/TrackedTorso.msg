# One figure's track in a TorsoArray (thesis 6.3.1: several people).
int32 track_id                            # stable while the figure is tracked; never reused by a node
string state                              # "tracked": seen this frame; "occluded": merged into one blob with
                                          # another figure; "held": not seen. Not tracked: box predicted
sensor_msgs/RegionOfInterest box          # torso box in input pixels; width = height = 0 when there is none
float32 confidence                        # as TorsoStamped.confidence; below 0.1 while held with its blob gone
sensor_msgs/RegionOfInterest figure_box   # the figure's bounding box (predicted while held)
Segment[] segments                        # the figure's segments, largest area first; empty while held
int32 torso_segment                       # index in segments of the torso's segment, -1 if none
uint32 age                                # frames since the track was created
uint32 missed                             # consecutive frames it was not seen (0 when tracked)
bool has_position                         # true when position and size come from a depth image (issue 18)
geometry_msgs/Point position              # torso centre [m] in the depth image's optical frame
geometry_msgs/Vector3 size                # torso box at that depth [m]: x width, y height, z 0
