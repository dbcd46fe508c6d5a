#include <torso_tracker/figure_tracking.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <tuple>
#include <vector>

namespace torso_tracker
{
namespace
{
// A held track's confidence (<= 1) times this is below 0.1 (see FigureTracker::unseen).
constexpr float kHeldConfidenceFactor = 0.099f;
// People who overlap in a blob are each about as tall as it (perspective changes that little within a group);
// a track of a figure under half the blob's height was a fragment (a foot, a leg cut off by the background),
// and makes no merge: the person's track continues from the blob.
constexpr float kMergeMinHeight = 0.5f;

bool personSized(const TrackPrediction& track, const FigureObservation& blob)
{
  return track.box.height >= kMergeMinHeight * blob.box.height;
}

// Drops the segmentations without a figure; the observations of the others (with their appearances, when given).
std::vector<FigureObservation> observeFigures(std::vector<Segmentation>& figures, std::vector<Appearance>& appearances)
{
  std::vector<FigureObservation> seen;
  seen.reserve(figures.size());
  size_t kept = 0;
  for (size_t f = 0; f < figures.size(); ++f)
  {
    if (!figures[f].has_figure())
      continue;
    seen.push_back(torso_tracker::observe(figures[f]));
    if (f < appearances.size())
      seen.back().appearance = std::move(appearances[f]);
    if (kept != f)
      figures[kept] = std::move(figures[f]);
    ++kept;
  }
  figures.resize(kept);
  return seen;
}
}  // namespace

const char* toString(TrackState state)
{
  switch (state)
  {
    case TrackState::Tracked:
      return "tracked";
    case TrackState::Occluded:
      return "occluded";
    case TrackState::Held:
      return "held";
  }
  return "";
}

FigureObservation observe(const Segmentation& segmentation)
{
  FigureObservation o;
  double area = 0.0, x = 0.0, y = 0.0;
  for (const Segment& s : segmentation.segments)
  {
    area += s.area;
    x += s.area * s.centroid.x;
    y += s.area * s.centroid.y;
  }
  o.area = segmentation.figure_area > 0.0 ? segmentation.figure_area : area;
  if (area > 0.0)
    o.centroid = cv::Point2f(static_cast<float>(x / area), static_cast<float>(y / area));
  o.box = cv::Rect2f(segmentation.figure_box);
  if (o.box.area() <= 0.f)
  {
    for (const Segment& s : segmentation.segments)
      o.box = o.box.area() > 0.f ? (o.box | s.box) : s.box;
  }
  return o;
}

namespace
{
// The gated cost of position and size (without colours); negative outside the gate.
double shapeCost(const TrackPrediction& track, const FigureObservation& figure, const FigureTrackingParams& params)
{
  if (!(track.area > 0.0) || !(figure.area > 0.0))
    return -1.0;
  const double unit = std::max(1.0, track.box.height > 0.f ? static_cast<double>(track.box.height) : std::sqrt(track.area));
  const double distance = std::hypot(figure.centroid.x - track.centroid.x, figure.centroid.y - track.centroid.y) / unit;
  if (track.merged)
  {
    // Out of a merge: what a silhouette keeps is its size and where its feet stand (the depth), not its
    // position along the image, which may be anywhere within the blob.
    if ((figure.box & track.merge_box).area() <= 0.f || !(figure.box.height > 0.f))
      return -1.0;
    const double height_ratio = std::abs(std::log(figure.box.height / std::max(1.f, track.box.height)));
    if (height_ratio > std::log(std::max(1.0, params.gate_area_ratio)))
      return -1.0;
    return height_ratio + std::abs(figure.box.br().y - track.box.br().y) / unit + 0.25 * distance;
  }
  const double log_ratio = std::abs(std::log(figure.area / track.area));
  if (distance > params.gate_distance || log_ratio > std::log(std::max(1.0, params.gate_area_ratio)))
    return -1.0;
  return distance + log_ratio;
}

// A lost track found again by its colours near where it was lost (see associationCost); negative when not.
double reidentificationCost(const TrackPrediction& track, const FigureObservation& figure,
                            const FigureTrackingParams& params, double colour_distance)
{
  if (track.missed <= 0 || track.merged || !(params.reid_distance > 0.0) || colour_distance > params.reid_appearance)
    return -1.0;
  const double unit = std::max(1.0, static_cast<double>(track.box.height));
  const double distance = std::hypot(figure.centroid.x - track.lost_at.x, figure.centroid.y - track.lost_at.y) / unit;
  const double log_ratio = std::abs(std::log(figure.area / track.area));
  if (distance > params.reid_distance || log_ratio > std::log(std::max(1.0, params.gate_area_ratio)))
    return -1.0;
  return distance + log_ratio;
}
}  // namespace

double associationCost(const TrackPrediction& track, const FigureObservation& figure,
                       const FigureTrackingParams& params)
{
  double cost = shapeCost(track, figure, params);
  if (!(params.appearance_weight > 0.0))
    return cost;
  // Colours tell apart people of the same size at the same place (crossing, coming out of a merge).
  const double d = appearanceDistance(track.appearance, figure.appearance);
  if (d < 0.0)
    return cost;
  if (cost < 0.0)
    cost = reidentificationCost(track, figure, params, d);
  return cost < 0.0 || d > params.appearance_gate ? -1.0 : cost + params.appearance_weight * d;
}

Association associate(const std::vector<TrackPrediction>& tracks, const std::vector<FigureObservation>& figures,
                      const FigureTrackingParams& params)
{
  Association a;
  a.track_of_figure.assign(figures.size(), Association::kNone);
  a.figure_of_track.assign(tracks.size(), -1);
  a.merge_of_track.assign(tracks.size(), -1);
  std::vector<std::vector<double>> cost(tracks.size(), std::vector<double>(figures.size(), -1.0));
  for (size_t t = 0; t < tracks.size(); ++t)
    for (size_t f = 0; f < figures.size(); ++f)
      cost[t][f] = associationCost(tracks[t], figures[f], params);

  // Merges: people overlapping in a binary image are one blob. Updating either track from it would drag that
  // track's position and speed towards the other person; holding both on their motion keeps the identities
  // apart until the blob splits again.
  std::vector<bool> merged_figure(figures.size(), false);
  for (size_t f = 0; f < figures.size(); ++f)
  {
    std::vector<size_t> inside;
    double largest = 0.0;
    bool was_merged = false, elsewhere = false;
    for (size_t t = 0; t < tracks.size(); ++t)
    {
      if (a.merge_of_track[t] >= 0 || !figures[f].box.contains(tracks[t].centroid) ||
          !personSized(tracks[t], figures[f]))
        continue;
      inside.push_back(t);
      largest = std::max(largest, tracks[t].area);
      was_merged = was_merged || tracks[t].merged;
      for (size_t g = 0; g < figures.size(); ++g)
        elsewhere = elsewhere || (g != f && cost[t][g] >= 0.0);
    }
    // A merge goes on (however small the blob gets: full overlap) until one of its tracks has a figure of its
    // own within the gate again.
    const bool continues = was_merged && !elsewhere;
    if (inside.size() < 2 || !(continues || figures[f].area >= params.merge_area_ratio * largest))
      continue;
    merged_figure[f] = true;
    for (size_t t : inside)
      a.merge_of_track[t] = static_cast<int>(f);
  }

  // Then one to one, cheapest gated pair first (greedy: there are a handful of figures, and the gate leaves few
  // pairs competing).
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t t = 0; t < tracks.size(); ++t)
    for (size_t f = 0; f < figures.size(); ++f)
      if (cost[t][f] >= 0.0 && a.merge_of_track[t] < 0 && !merged_figure[f])
        pairs.emplace_back(cost[t][f], t, f);
  std::sort(pairs.begin(), pairs.end());
  for (const auto& [c, t, f] : pairs)
  {
    if (a.figure_of_track[t] >= 0 || a.track_of_figure[f] >= 0)
      continue;
    a.figure_of_track[t] = static_cast<int>(f);
    a.track_of_figure[f] = static_cast<int>(t);
  }
  // A merged figure is accounted for: mark it so no track is started from it.
  for (size_t f = 0; f < figures.size(); ++f)
    if (merged_figure[f])
      a.track_of_figure[f] = Association::kMerged;
  return a;
}

FigureTracker::FigureTracker(const FigureTrackingParams& params, const TrackerParams& tracker,
                             const LabellingParams& labelling, bool label_parts)
{
  setParams(params, tracker, labelling, label_parts);
}

void FigureTracker::setParams(const FigureTrackingParams& params, const TrackerParams& tracker,
                              const LabellingParams& labelling, bool label_parts)
{
  params_ = params;
  tracker_params_ = tracker;
  labelling_params_ = labelling;
  label_parts_ = label_parts;
  for (Track& t : tracks_)
  {
    t.tracker.setParams(tracker);
    t.labeller.setParams(labelling);
  }
}

void FigureTracker::reset()
{
  tracks_.clear();
  stamps_.forget();
}

std::vector<cv::Point2f> FigureTracker::predictedCentroids(double stamp) const
{
  std::vector<cv::Point2f> out;
  out.reserve(tracks_.size());
  if (stamps_.isBefore(stamp))
    return out;  // update() will drop them all
  for (const Track& t : tracks_)
    if (t.confirmed)  // a blob seen once or twice must not cut a person in two
      out.push_back(predict(t, stamp).centroid);
  return out;
}

TrackPrediction FigureTracker::predict(const Track& track, double stamp) const
{
  TrackPrediction p;
  const cv::Point2f shift = track.velocity * static_cast<float>(stamp - track.stamp);
  p.centroid = track.centroid + shift;
  p.area = track.area;
  p.box = track.figure_box + shift;
  p.merged = track.merged;
  p.merge_box = track.merge_box;
  p.appearance = track.appearance;
  p.missed = track.missed;
  p.lost_at = track.lost_at;
  return p;
}

// box_median_frames: each edge of `box` (this frame's) relative to the figure (x from its centroid, y from its top,
// in its heights) is kept when it is within box_median_tolerance of the median of the track's last frames, else it
// is that median: an edge that jumped for a frame or two (the head outside the column the top is read in, an arm
// taken for the trunk) is put back where the figure's last frames had it; the others are this frame's own.
void FigureTracker::medianBox(Track& track, const FigureObservation& seen, cv::Rect2f& box) const
{
  const size_t n = static_cast<size_t>(std::max(0, params_.box_median_frames));
  const float h = seen.box.height;
  if (n <= 1 || !(h > 0.f) || !(box.area() > 0.f))
  {
    track.relative_boxes.clear();
    return;
  }
  const float cx = seen.centroid.x, top = seen.box.y;
  const cv::Vec4f own((box.x - cx) / h, (box.y - top) / h, (box.x + box.width - cx) / h,
                      (box.y + box.height - top) / h);
  track.relative_boxes.push_back(own);
  if (track.relative_boxes.size() > n)
    track.relative_boxes.erase(track.relative_boxes.begin(),
                               track.relative_boxes.end() - static_cast<std::ptrdiff_t>(n));
  std::vector<float> v(track.relative_boxes.size());
  cv::Vec4f m;
  for (int k = 0; k < 4; ++k)
  {
    for (size_t i = 0; i < v.size(); ++i)
      v[i] = track.relative_boxes[i][k];
    std::sort(v.begin(), v.end());
    const size_t mid = v.size() / 2;
    m[k] = v.size() % 2 ? v[mid] : 0.5f * (v[mid - 1] + v[mid]);
    if (std::abs(own[k] - m[k]) <= static_cast<float>(params_.box_median_tolerance))
      m[k] = own[k];
  }
  if (m[2] > m[0] && m[3] > m[1])
    box = cv::Rect2f(cx + m[0] * h, top + m[1] * h, (m[2] - m[0]) * h, (m[3] - m[1]) * h);
}

FigureResult FigureTracker::observed(Track& track, Segmentation segmentation, const FigureObservation& seen,
                                     double stamp)
{
  FigureResult r;
  r.torso = track.tracker.update(segmentation, stamp);
  if (label_parts_)
    track.labeller.label(segmentation, r.torso);  // thesis 6.1: head, arms, legs beside the torso
  else if (r.torso.valid && r.torso.segment_index >= 0 &&
           r.torso.segment_index < static_cast<int>(segmentation.segments.size()))
    segmentation.segments[static_cast<size_t>(r.torso.segment_index)].label = "torso";

  if (track.missed > 0 || track.merged)
    track.relative_boxes.clear();  // after a miss or a merge the figure is another shape: start again
  const double dt = stamp - track.stamp;
  // After a miss its centroid was a prediction (or a place held inside a merge), not where the person was: a
  // speed from there would send the next prediction off. It keeps its speed until seen twice in a row.
  if (track.hits > 0 && dt > 0.0 && track.missed == 0)
  {
    // Smoothed: the centroid swings with the limbs from frame to frame.
    const cv::Point2f v = (seen.centroid - track.centroid) / static_cast<float>(dt);
    track.velocity = track.hits == 1 ? v : 0.5f * (track.velocity + v);
  }
  // The colour model learns only from a figure about the size it learnt from last: a blob that grew by a merge
  // with someone the tracker did not see as a person would teach it the other person's colours (it learns again
  // once the figure is back to about that size; a person who comes nearer grows slowly, and is learnt).
  const double ratio = params_.merge_area_ratio;
  if (!track.merged && seen.appearance.valid() &&
      (!track.appearance.valid() || (seen.area < ratio * track.appearance_area && seen.area * ratio > track.appearance_area)))
  {
    learnAppearance(track.appearance, seen.appearance, track.appearance.valid() ? params_.appearance_rate : 1.0);
    track.appearance_area = seen.area;
  }
  track.centroid = track.lost_at = seen.centroid;
  track.area = seen.area;
  track.figure_box = seen.box;
  track.stamp = stamp;
  ++track.hits;
  track.missed = track.occluded = 0;
  track.merged = false;
  track.confirmed = track.confirmed || track.hits >= params_.confirm_frames;
  // Evidence grows with the frames seen: a blob that appears for one frame (noise, a person's cut-off limb) is
  // reported, if at all, with a confidence below what a steady track gets.
  if (!track.confirmed)
    r.torso.confidence *= static_cast<float>(track.hits) / static_cast<float>(std::max(1, params_.confirm_frames));
  if (r.torso.valid)
    medianBox(track, seen, r.torso.box);
  if (r.torso.valid)
  {
    track.last_torso = r.torso;
    track.torso_offset = r.torso.box.tl() - seen.centroid;
  }

  r.state = TrackState::Tracked;
  r.figure_box = seen.box;
  r.segmentation = std::move(segmentation);
  return r;
}

FigureResult FigureTracker::unseen(Track& track, const FigureObservation* merge, double stamp)
{
  ++track.missed;
  track.merged = merge != nullptr;
  track.tracker.update(Segmentation(), stamp);  // counts the miss; resets its window after max_missed_frames

  // On along its motion; inside a merge, never out of the blob (a person who stops behind another stays).
  const TrackPrediction p = predict(track, stamp);
  cv::Point2f centroid = p.centroid;
  if (merge)
  {
    ++track.occluded;
    track.merge_box = merge->box;
    // The longer a merge, the less the motion before it says where someone is: people meet, stop, turn.
    track.velocity *= static_cast<float>(params_.merge_velocity_decay);
    centroid.x = std::min(std::max(centroid.x, merge->box.x), merge->box.x + merge->box.width);
    centroid.y = std::min(std::max(centroid.y, merge->box.y), merge->box.y + merge->box.height);
    track.lost_at = centroid;
  }
  track.figure_box += centroid - track.centroid;
  track.centroid = centroid;
  track.stamp = stamp;

  FigureResult r;
  r.state = merge ? TrackState::Occluded : TrackState::Held;
  r.figure_box = track.figure_box;
  if (track.last_torso.valid)
  {
    r.torso.valid = true;
    r.torso.box = cv::Rect2f(centroid + track.torso_offset, track.last_torso.box.size());
    r.torso.confidence = track.last_torso.confidence *
                         static_cast<float>(std::pow(params_.held_confidence_decay, track.missed));
    // Its blob is gone: the box is a guess where nobody may be. Below 0.1, so a consumer that keeps entries of
    // confidence >= 0.1 shows no ghost; the track still continues if its figure comes back.
    if (!merge)
      r.torso.confidence *= kHeldConfidenceFactor;
    r.torso.source = "predicted";
  }
  return r;
}

bool FigureTracker::expired(const Track& track) const
{
  // Inside a merge the blob is still in view: it is kept far longer than when it is lost altogether.
  return !track.confirmed ? track.missed > 0
                          : (track.merged ? track.occluded > params_.occlusion_frames
                                          : track.missed - track.occluded > params_.hold_frames);
}

FigureFrame FigureTracker::update(std::vector<Segmentation> figures, double stamp, std::vector<Appearance> appearances)
{
  FigureFrame frame;
  if (!std::isfinite(stamp))
    return frame;
  if (stamps_.isBefore(stamp))
  {
    reset();  // a looping bag or a restarted driver: the predictions would mix two time lines
    frame.reset = true;
  }
  stamps_.wentBackwards(stamp);  // remembers it

  const std::vector<FigureObservation> seen = observeFigures(figures, appearances);
  std::vector<TrackPrediction> predicted;
  predicted.reserve(tracks_.size());
  for (const Track& t : tracks_)
    predicted.push_back(predict(t, stamp));
  const Association a = associate(predicted, seen, params_);

  std::vector<FigureResult> results;
  results.reserve(tracks_.size() + figures.size());
  for (size_t t = 0; t < tracks_.size(); ++t)
  {
    const int f = a.figure_of_track[t], m = a.merge_of_track[t];
    if (f >= 0)
      results.push_back(observed(tracks_[t], std::move(figures[static_cast<size_t>(f)]), seen[static_cast<size_t>(f)],
                                 stamp));
    else
      results.push_back(unseen(tracks_[t], m >= 0 ? &seen[static_cast<size_t>(m)] : nullptr, stamp));
  }
  for (size_t f = 0; f < figures.size(); ++f)
  {
    if (a.track_of_figure[f] == Association::kMerged)
      frame.merged.push_back(std::move(figures[f]));
    if (a.track_of_figure[f] != Association::kNone)
      continue;
    tracks_.emplace_back(next_id_++, tracker_params_, labelling_params_);
    results.push_back(observed(tracks_.back(), std::move(figures[f]), seen[f], stamp));
  }

  // Age, drop, and the primary figure. Tracks were created in id order, so results stay sorted by id.
  std::vector<Track> kept;
  kept.reserve(tracks_.size());
  double largest_seen = -1.0;
  int oldest_confirmed = -1, largest = -1;
  for (size_t t = 0; t < tracks_.size(); ++t)
  {
    Track& track = tracks_[t];
    ++track.age;
    if (expired(track))
      continue;
    FigureResult& r = results[t];
    r.track_id = track.id;
    r.confirmed = track.confirmed;
    // Early: a person's first frames. An unconfirmed track is dropped at its first miss, so no ghost is held.
    r.published = track.confirmed || (params_.publish_unconfirmed && r.state == TrackState::Tracked);
    r.age = track.age;
    r.missed = track.missed;
    const int index = static_cast<int>(frame.figures.size());
    if (r.state != TrackState::Held && track.confirmed && oldest_confirmed < 0)
      oldest_confirmed = index;
    if (r.state == TrackState::Tracked && track.area > largest_seen)
    {
      largest_seen = track.area;
      largest = index;
    }
    frame.figures.push_back(std::move(r));
    kept.push_back(std::move(track));
  }
  tracks_ = std::move(kept);
  frame.primary = oldest_confirmed >= 0 ? oldest_confirmed : largest;
  if (frame.primary >= 0)
    frame.figures[static_cast<size_t>(frame.primary)].torso.reset |= frame.reset;
  return frame;
}

}  // namespace torso_tracker
