// The pixels of a box of the core: the one place where the core's coordinates meet the pixel grid's.
#pragma once

#include <opencv2/core.hpp>

namespace torso_tracker
{

/// The core's coordinates put pixel (i, j)'s centre at (i, j), as cv::findContours, cv::moments and so the contours,
/// runs and moments every box is made of do: a silhouette whose columns are xa..xb has its contour at x = xa and
/// x = xb. A cv::Rect (and the ROI of the messages, the generator's ground truth and the camera labels, whose IoU
/// reads a box as [x, x + width)) counts pixels: columns x .. x + width - 1.
/// pixelBox gives the pixels whose centres lie in `box` (edges included), clipped to an image of `size`: the box of
/// a contour running through the centres of columns xa..xb holds exactly those columns. Per axis, a box that holds
/// no pixel centre (narrower than a pixel, between two) gets the pixel its centre lies in. Empty when `box` is
/// empty, not finite or outside the image.
/// (Before issue 15's seventh round the ROI was floor(x) .. ceil(x + width): half a pixel left of the box and on
/// average a pixel wider and taller than it.)
cv::Rect pixelBox(const cv::Rect2f& box, const cv::Size& size);

}  // namespace torso_tracker
