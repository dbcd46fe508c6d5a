#include <torso_tracker/ros/feature_csv.hpp>

#include <cstdio>

namespace torso_tracker
{

std::string FeatureCsv::open(const std::string& path)
{
  out_.open(path, std::ios::out | std::ios::trunc);
  if (!out_)
    return "cannot create features file '" + path + "'";
  out_ << "seq,stamp,track_id,primary,track_confirmed,valid,state,source,box_x,box_y,box_w,box_h,"
          "figure_x,figure_y,figure_w,figure_h,confidence,thesis_confidence";
  for (const std::string& n : confidenceFeatureNames())
    out_ << ',' << n;
  out_ << '\n';
  return std::string();
}

void FeatureCsv::write(uint32_t seq, double stamp, const ProcessedFrame& frame)
{
  char buf[64];
  for (const ProcessedFrame::FigureFeatures& f : frame.features)
  {
    std::snprintf(buf, sizeof buf, "%.6f", stamp);
    out_ << seq << ',' << buf << ',' << f.track_id << ',' << f.primary << ',' << f.confirmed << ',' << f.valid << ','
         << f.state << ',' << f.source;
    for (float v : {f.box.x, f.box.y, f.box.width, f.box.height, f.figure_box.x, f.figure_box.y, f.figure_box.width,
                    f.figure_box.height, f.confidence, f.area_confidence})
    {
      std::snprintf(buf, sizeof buf, ",%.6g", v);
      out_ << buf;
    }
    for (double v : f.x)
    {
      std::snprintf(buf, sizeof buf, ",%.6g", v);
      out_ << buf;
    }
    out_ << '\n';
  }
}

}  // namespace torso_tracker
