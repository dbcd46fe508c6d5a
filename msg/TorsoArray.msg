# Every tracked figure in one input image (thesis 6.3.1).
std_msgs/Header header    # the input image's header, unchanged
TrackedTorso[] torsos     # one entry per live track, oldest track (lowest id) first
int32 primary             # index in torsos of the figure that `torso` publishes, -1 if none
