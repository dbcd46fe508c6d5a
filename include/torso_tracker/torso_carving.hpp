// The torso segment cut along the torso box (not the thesis). A silhouette has no narrowing where an arm hangs
// against the body or the legs stand together, so no chord of the triangulation separates them from the torso:
// the torso segment carries them (on the evaluation set half of its pixels were arms and legs). The torso
// box (bodyProportionBox) knows where the torso ends; the parts of the torso segment outside it become
// segments of their own: above it the neck, beside it an arm, below it the legs (one segment each).
#pragma once

#include <torso_tracker/types.hpp>

namespace torso_tracker
{
struct CarvedTorso
{
  Segmentation segmentation;  ///< sorted by area again; links renumbered, one link per new piece to the torso
  int torso_index = -1;       ///< the torso's segment in it (-1 when the input had none)
};

/// Cuts segmentation.segments[torso_index] along `box` (pixels) narrowed by a tenth of its width on each side
/// and lowered by 0.133 of its height (the torso's own columns, the pelvis). Pieces smaller than min_fraction of the figure
/// stay with the torso. With `labels`, the pieces are labelled "head" (above), "arm" (beside) or "leg"
/// (below), and the torso piece "torso"; upright, what of a leg segment lies in the box lowered (the pelvis) and
/// what of an arm segment lies in the narrowed box goes to the torso too; without, only the torso. An invalid index or an empty box returns
/// the input unchanged. With lean != 0 [rad], box is in the frame of the image turned by -lean about pivot (a
/// leaning body's box, leaningTorsoBox): above, beside and below are the body's.
CarvedTorso carveTorso(const Segmentation& segmentation, int torso_index, const cv::Rect2f& box,
                       double min_fraction, bool labels, float lean = 0.f, const cv::Point2f& pivot = cv::Point2f());

}  // namespace torso_tracker
