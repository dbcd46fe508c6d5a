// Core results <-> torso_tracker messages.
#pragma once

#include <torso_tracker/pipeline.hpp>
#include <torso_tracker/ros/msgs.hpp>

#include <geometry_msgs/Polygon.h>
#include <sensor_msgs/RegionOfInterest.h>
#include <std_msgs/Header.h>

#include <vector>

namespace torso_tracker
{

/// Box -> ROI clipped to a width x height image: the pixels whose centres lie in the box (pixelBox, pixel_box.hpp:
/// the core puts pixel (i, j)'s centre at (i, j), the ROI counts pixels). An empty or fully outside box gives all zeros.
sensor_msgs::RegionOfInterest toRoi(const cv::Rect2f& box, int image_width, int image_height);
/// A rectangle that already counts pixels (a figure box: cv::boundingRect, moved by a prediction) -> ROI clipped to
/// the image: floor of the top-left, ceil of the bottom-right. An empty or fully outside rectangle gives all zeros.
sensor_msgs::RegionOfInterest pixelRectToRoi(const cv::Rect2f& rect, int image_width, int image_height);
cv::Rect2f fromRoi(const sensor_msgs::RegionOfInterest& roi);

/// Closed outline (last -> first implied) as a Polygon with z = 0.
geometry_msgs::Polygon toPolygon(const std::vector<cv::Point2f>& outline);
std::vector<cv::Point2f> fromPolygon(const geometry_msgs::Polygon& polygon);

SegmentMsg toMsg(const Segment& segment);
/// Fills outline, area and label (the message holds nothing else).
Segment fromMsg(const SegmentMsg& msg);

/// The message for one processed frame. `header` is copied unchanged. A frame that was refused, has no
/// figure or no valid torso gives an empty box and confidence 0; torso_segment is -1 unless the torso is
/// one of the segments. Segments keep the core's order (largest area first).
TorsoStamped toMsg(const FrameResult& result, const std_msgs::Header& header, int image_width, int image_height);

/// One figure's track: id, state ("tracked", "occluded", "held"), boxes clipped like toRoi, segments.
TrackedTorso toMsg(const FigureResult& figure, int image_width, int image_height);

/// Every confirmed track (and the primary one, confirmed or not), lowest id first; primary indexes it (-1 if
/// none). A refused frame gives an empty array with primary -1.
TorsoArray toArrayMsg(const FrameResult& result, const std_msgs::Header& header, int image_width, int image_height);

}  // namespace torso_tracker
