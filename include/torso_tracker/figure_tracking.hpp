// Several people (thesis 6.3.1): one track per figure, each with its own torso tracker and body labeller,
// associated frame to frame by position and area, held through short occlusions and dropped.
#pragma once

#include <torso_tracker/appearance.hpp>
#include <torso_tracker/body_labelling.hpp>
#include <torso_tracker/torso_tracking.hpp>
#include <torso_tracker/stamp_order.hpp>
#include <torso_tracker/types.hpp>

#include <string>
#include <vector>

namespace torso_tracker
{

struct FigureTrackingParams
{
  int max_figures = 12;              ///< connected components tracked at most, largest first (1: the thesis)
  double min_figure_fraction = 0.0;  ///< a component below this fraction of the largest one's area is no figure
  double min_image_fraction = 0.001; ///< nor one below this fraction of the image's pixels
  double max_bridge = 0.2;           ///< two tracks in one component: cut it where it is this thin (x its height)
  double gate_distance = 0.5;        ///< gate: centroid within this many figure heights of the prediction
  double gate_area_ratio = 3.0;      ///< gate: area within this factor of the track's (either way)
  double merge_area_ratio = 1.4;     ///< a figure this much larger than a track, over two predictions, is a merge
  int hold_frames = 30;              ///< frames a track is kept unseen (predicted) before it is dropped
  int occlusion_frames = 300;        ///< frames a track is kept inside a merge (its blob is still in view)
  int confirm_frames = 3;            ///< a track is published once it was seen this many frames in a row; before,
                                     ///< its confidence is scaled by frames seen / confirm_frames
  bool publish_unconfirmed = false;  ///< also publish a track before it is confirmed, while it is seen (from its
                                     ///< first frame; unconfirmed, it is still dropped at its first miss)
  double held_confidence_decay = 0.9;///< confidence factor per unseen frame
  double merge_velocity_decay = 0.95;///< speed factor per frame inside a merge
  // Appearance (camera path, issue 15: only when the pipeline is given the colour image).
  double appearance_weight = 2.0;    ///< association cost per unit of colour distance (0..1, appearance.hpp); 0 = off
  double appearance_gate = 1.0;      ///< a figure whose colour distance to a track's exceeds this cannot continue it
  double appearance_rate = 0.1;      ///< share of a sight a track's colour model learns per frame it is seen alone
  double reid_distance = 2.0;        ///< a lost track can continue on a figure this many heights from where it was
                                     ///< lost (not only near its prediction) when their colours agree; 0 = off
  double reid_appearance = 0.3;      ///< ... within this colour distance
  /// A torso box edge that jumps (camera path, issue 15): per track seen alone, the last this many frames' box edges
  /// relative to the figure (left and right from its centroid, top and bottom from its top, in figure heights) are
  /// kept; an edge of this frame's box further than box_median_tolerance from their median is put at the median (a
  /// head outside the column the top is read in moved the box down by a sixth of the figure for a frame or two),
  /// the others stay this frame's. Restarts after a miss or a merge. 0 or 1 = off.
  int box_median_frames = 0;
  double box_median_tolerance = 0.08;  ///< ... in figure heights
};

/// What the association knows of a figure in the current frame.
struct FigureObservation
{
  cv::Point2f centroid;  ///< area-weighted centroid of the figure's segments
  double area = 0.0;     ///< figure area [px^2]
  cv::Rect2f box;        ///< figure bounding box
  Appearance appearance; ///< its colours; invalid without a camera image
};

/// Centroid, area and bounding box of a segmented figure (its segments' area-weighted centroid).
FigureObservation observe(const Segmentation& segmentation);

/// What the association knows of a track: where its figure is predicted this frame.
struct TrackPrediction
{
  cv::Point2f centroid;  ///< predicted centroid
  double area = 0.0;     ///< last seen area
  cv::Rect2f box;        ///< predicted figure box (last seen size); its height is the unit of the distance gate
  bool merged = false;   ///< its figure was merged with another's in the previous frame
  cv::Rect2f merge_box;  ///< that merged blob's box
  Appearance appearance; ///< the track's colour model; invalid when it has none
  int missed = 0;        ///< frames it has not been seen (0: seen last frame)
  cv::Point2f lost_at;   ///< where it was last seen (or, inside a merge, held), while missed > 0
};

/// The gating rule: a figure can continue a track when its centroid is within gate_distance track heights of
/// the prediction and its area within a factor gate_area_ratio of the track's; the cost of the pair is the
/// distance in heights + |ln(area ratio)|. A track coming out of a merge cannot trust its predicted position
/// (people who meet may turn back or walk on): a figure overlapping the merge's box can continue it, at the
/// cost |ln(height ratio)| + the feet's height difference in heights + a quarter of the distance to the
/// prediction, with the height ratio gated by gate_area_ratio. When both have an appearance, their colour
/// distance d is gated by appearance_gate and adds appearance_weight * d to the cost. A lost track (missed, not
/// in a merge) outside that gate can still continue on a figure within reid_distance heights of where it was
/// lost whose colour distance is at most reid_appearance (people who stop behind someone do not go on along
/// their motion): cost that distance + |ln(area ratio)| + appearance_weight * d. Returns a negative value
/// outside the gate.
double associationCost(const TrackPrediction& track, const FigureObservation& figure,
                       const FigureTrackingParams& params);

struct Association
{
  static constexpr int kNone = -1;    ///< track_of_figure: continues no track (starts one); the other vectors: none
  static constexpr int kMerged = -2;  ///< track_of_figure: a merge of tracks (starts none)
  std::vector<int> track_of_figure;  ///< per figure: the track it continues, kNone or kMerged
  std::vector<int> figure_of_track;  ///< per track: the figure it continues, -1 when unseen this frame
  std::vector<int> merge_of_track;   ///< per track: the figure it is merged into, -1 when none
};

/// Assigns figures to tracks. Merges first: a figure whose box holds the predicted centroids of two or more
/// tracks, and is merge_area_ratio larger than the largest of them (or was a merge of them last frame), is a
/// merge: those tracks are held, the figure starts no track. Then the cheapest gated pairs first, one to one.
Association associate(const std::vector<TrackPrediction>& tracks, const std::vector<FigureObservation>& figures,
                      const FigureTrackingParams& params);

enum class TrackState
{
  Tracked,   ///< seen this frame
  Occluded,  ///< its figure merged with another's: predicted
  Held,      ///< not seen: predicted
};
const char* toString(TrackState state);

/// One track's answer for one frame.
struct FigureResult
{
  int track_id = 0;
  TrackState state = TrackState::Tracked;
  bool confirmed = false;     ///< seen confirm_frames in a row at least once
  bool published = false;     ///< on torsos: confirmed, or seen this frame with publish_unconfirmed
  int age = 0;                ///< frames since creation
  int missed = 0;             ///< consecutive unseen frames
  cv::Rect2f figure_box;      ///< seen or predicted
  Segmentation segmentation;  ///< this frame's segments (labelled); empty unless tracked
  TorsoEstimate torso;        ///< tracked: the torso tracker's answer; else the last box moved by the prediction
};

struct FigureFrame
{
  std::vector<FigureResult> figures;  ///< every live track, lowest id first (unconfirmed ones included)
  int primary = -1;                   ///< index of the primary figure, -1 when no track was seen this frame
  std::vector<Segmentation> merged;   ///< blobs of several overlapping people (their tracks are occluded)
  bool reset = false;                 ///< the stamp went backwards: every track was dropped first
};

/// Tracks of several figures. Ids start at 1 and are never reused (until reset(), which keeps counting).
class FigureTracker
{
public:
  FigureTracker(const FigureTrackingParams& params, const TrackerParams& tracker, const LabellingParams& labelling,
                bool label_parts);
  void setParams(const FigureTrackingParams& params, const TrackerParams& tracker, const LabellingParams& labelling,
                 bool label_parts);

  /// One frame: one segmentation per figure (any order) at `stamp` [s]. The primary figure is the oldest
  /// confirmed track seen (tracked or merged) this frame, else the track of the largest figure seen.
  /// `appearances`: empty, or one per figure (its colours in the camera image, measureAppearance()).
  FigureFrame update(std::vector<Segmentation> figures, double stamp,
                     std::vector<Appearance> appearances = std::vector<Appearance>());

  void reset();
  size_t size() const { return tracks_.size(); }

  /// Where every confirmed track's figure centroid is expected at `stamp` (for cutting bridges between people).
  std::vector<cv::Point2f> predictedCentroids(double stamp) const;

private:
  struct Track
  {
    int id = 0;
    TorsoTracker tracker;
    BodyLabeller labeller;
    cv::Point2f centroid;   ///< at `stamp`: seen, or predicted while unseen
    cv::Point2f velocity;   ///< px/s, smoothed
    double area = 0.0;      ///< last seen
    cv::Rect2f figure_box;  ///< last seen size, at `centroid`
    double stamp = 0.0;
    TorsoEstimate last_torso;  ///< last valid estimate while seen
    cv::Point2f torso_offset;  ///< its box's top-left relative to the centroid then
    cv::Rect2f merge_box;      ///< the blob it is merged into (while occluded)
    Appearance appearance;     ///< colour model, learnt while seen alone
    cv::Point2f lost_at;       ///< where it was last seen, or held inside a merge
    double appearance_area = 0.0;  ///< figure area when the colour model last learnt
    std::vector<cv::Vec4f> relative_boxes;  ///< box_median_frames: the last boxes' edges relative to the figure
    int age = 0, hits = 0, missed = 0, occluded = 0;
    bool confirmed = false, merged = false;
    Track(int id_, const TrackerParams& t, const LabellingParams& l) : id(id_), tracker(t), labeller(l) {}
  };
  TrackPrediction predict(const Track& track, double stamp) const;
  FigureResult observed(Track& track, Segmentation segmentation, const FigureObservation& seen, double stamp);
  FigureResult unseen(Track& track, const FigureObservation* merge, double stamp);
  void medianBox(Track& track, const FigureObservation& seen, cv::Rect2f& box) const;
  /// Drop the track after this frame's ageing: unconfirmed and missed, or missed / occluded too long.
  bool expired(const Track& track) const;

  FigureTrackingParams params_;
  TrackerParams tracker_params_;
  LabellingParams labelling_params_;
  bool label_parts_ = true;
  std::vector<Track> tracks_;
  int next_id_ = 1;
  StampOrder<double> stamps_;
};

}  // namespace torso_tracker
