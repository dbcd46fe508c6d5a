# One flow-discretization segment of the figure.
geometry_msgs/Polygon polygon   # outline in input-image pixels (x right, y down, z = 0), closed
float32 area                    # pixels^2
string label                    # "torso", "head", "arm", "leg" (two segments may share one), or "" when not known
