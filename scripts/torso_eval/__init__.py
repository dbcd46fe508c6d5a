"""Synthetic silhouette sequences with torso ground truth, and the scoring of trackers against them.

Everything here except rosio imports only numpy and cv2, so the generator and the metrics can be
unit-tested without a ROS build.
"""
