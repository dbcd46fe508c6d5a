// The torso in 3-D on the messages: camera_info intrinsics, positions filled from a depth image, markers.
#include <torso_tracker/ros/depth_positions.hpp>
#include <torso_tracker/ros/parameters.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace torso_tracker
{
namespace
{
sensor_msgs::CameraInfo cameraInfo(double f, double cx, double cy)
{
  sensor_msgs::CameraInfo info;
  info.width = 320;
  info.height = 240;
  info.K = {f, 0, cx, 0, f, cy, 0, 0, 1};
  info.P = {f, 0, cx, 0, 0, f, cy, 0, 0, 0, 1, 0};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.D = {0, 0, 0, 0, 0};
  info.distortion_model = "plumb_bob";
  return info;
}

TEST(DepthPositions, IntrinsicsComeFromTheProjectionMatrixAndAZeroOneIsRejected)
{
  PinholeIntrinsics k;
  ASSERT_EQ(intrinsicsFromCameraInfo(cameraInfo(200, 159.5, 119.5), &k), "");
  EXPECT_DOUBLE_EQ(k.fx, 200.0);
  EXPECT_DOUBLE_EQ(k.cy, 119.5);
  EXPECT_NE(intrinsicsFromCameraInfo(sensor_msgs::CameraInfo(), &k), "");
}

TEST(DepthPositions, EveryTorsoWithABoxGetsAPositionAndAMarker)
{
  cv::Mat depth(240, 320, CV_16UC1, cv::Scalar(6000));
  depth(cv::Rect(100, 80, 40, 60)).setTo(cv::Scalar(2500));
  cv::Mat silhouette = cv::Mat::zeros(depth.size(), CV_8UC1);
  silhouette(cv::Rect(100, 80, 40, 60)).setTo(255);
  TorsoStamped torso;
  torso.box.x_offset = 100;
  torso.box.y_offset = 80;
  torso.box.width = 40;
  torso.box.height = 60;
  torso.torso_segment = -1;
  TorsoArray torsos;
  TrackedTorso t;
  t.track_id = 7;
  t.state = "tracked";
  t.box = torso.box;
  t.torso_segment = -1;
  torsos.torsos.push_back(t);
  TrackedTorso held = t;
  held.track_id = 8;
  held.box.width = 0;  // no box: no position
  torsos.torsos.push_back(held);
  PinholeIntrinsics k;
  ASSERT_EQ(intrinsicsFromCameraInfo(cameraInfo(200, 159.5, 119.5), &k), "");
  fillPositions(depth, silhouette, k, &torso, &torsos);
  ASSERT_TRUE(torso.has_position);
  EXPECT_NEAR(torso.position.z, 2.5 + TorsoPositionParams().surface_to_centre, 1e-6);
  EXPECT_LT(torso.position.x, 0.0);  // left of the principal point
  EXPECT_TRUE(torsos.torsos[0].has_position);
  EXPECT_FALSE(torsos.torsos[1].has_position);
  const visualization_msgs::MarkerArray markers = torsoMarkers(torsos, "camera_depth_optical_frame");
  ASSERT_EQ(markers.markers.size(), 3u);  // DELETEALL, box and text of track 7
  EXPECT_EQ(markers.markers[0].action, visualization_msgs::Marker::DELETEALL);
  EXPECT_EQ(markers.markers[1].header.frame_id, "camera_depth_optical_frame");
  EXPECT_EQ(markers.markers[1].id, 7);
  EXPECT_EQ(markers.markers[2].text, "7");
}
}  // namespace
}  // namespace torso_tracker

namespace torso_tracker
{
namespace
{
TEST(DepthPositions, TheTableRowsReachTheCoreAndItsDefaultsAreTheCores)
{
  const TorsoPositionParams core;
  const TorsoPositionParams from_defaults = toTorsoPositionParams(TorsoPositionConfig::__getDefault__());
  EXPECT_DOUBLE_EQ(from_defaults.surface_to_centre, core.surface_to_centre);
  EXPECT_DOUBLE_EQ(from_defaults.centre_row, core.centre_row);
  EXPECT_DOUBLE_EQ(from_defaults.centroid_weight, core.centroid_weight);
  EXPECT_DOUBLE_EQ(from_defaults.depth_band, core.depth_band);
  EXPECT_DOUBLE_EQ(from_defaults.cluster_width, core.cluster_width);
  TorsoPositionConfig config = TorsoPositionConfig::__getDefault__();
  config.surface_to_centre = 0.3;
  config.centre_row = 0.25;
  config.centroid_weight = 0.75;
  config.depth_band = 1.5;
  config.cluster_width = 0.3;
  const TorsoPositionParams p = toTorsoPositionParams(config);
  EXPECT_DOUBLE_EQ(p.surface_to_centre, 0.3);
  EXPECT_DOUBLE_EQ(p.centre_row, 0.25);
  EXPECT_DOUBLE_EQ(p.centroid_weight, 0.75);
  EXPECT_DOUBLE_EQ(p.depth_band, 1.5);
  EXPECT_DOUBLE_EQ(p.cluster_width, 0.3);
}

// config/depth.yaml raises the depth path's box (torso_top); config/depth_position.yaml moves the centre's row
// down in it, so the centre stays at the figure height where the cfg's centre_row put it on the box it was
// fitted on (0.18-0.48): otherwise raising the box for its IoU lifts the 3-D centre (issue 18's p95 tail).
TEST(DepthPositions, DepthPositionYamlKeepsTheCentreAtItsFigureHeightInTheRaisedDepthBox)
{
  const std::string dir = std::string(TORSO_TRACKER_SOURCE_DIR) + "/config/";
  TorsoPositionConfig position = TorsoPositionConfig::__getDefault__();
  ASSERT_EQ(loadPositionConfigFile(dir + "depth_position.yaml", &position), "");
  TorsoTrackerConfig tracker = defaultConfig();
  ASSERT_EQ(loadConfigFile(dir + "depth.yaml", &tracker), "");
  const double fitted = 0.18 + TorsoPositionConfig::__getDefault__().centre_row * (0.48 - 0.18);
  EXPECT_LT(tracker.torso_top, 0.18);
  EXPECT_GT(position.centre_row, TorsoPositionConfig::__getDefault__().centre_row);
  EXPECT_NEAR(tracker.torso_top + position.centre_row * (tracker.torso_bottom - tracker.torso_top), fitted, 0.01);
  // The file reaches the centre: its row in a 40 px box from row 100, on a flat torso at 2 m.
  cv::Mat depth(240, 320, CV_16UC1, cv::Scalar(2000));
  const cv::Rect box(140, 100, 30, 40);
  const TorsoPosition at = torsoPosition(depth, cv::Mat(), {}, box, PinholeIntrinsics{200, 200, 159.5, 119.5},
                                         toTorsoPositionParams(position));
  ASSERT_TRUE(at.valid);
  EXPECT_NEAR(at.centre.y, (100 + position.centre_row * 40 - 119.5) * at.centre.z / 200.0, 1e-9);
}

TEST(DepthPositions, APositionFileWithABadValueIsRejectedAndLeavesTheConfigAlone)
{
  const std::string path = ::testing::TempDir() + "bad_position.yaml";
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("centre_row: 0.5\ndepth_band: 9.0\n", f);
  std::fclose(f);
  TorsoPositionConfig config = TorsoPositionConfig::__getDefault__();
  const std::string error = loadPositionConfigFile(path, &config);
  EXPECT_NE(error.find("depth_band"), std::string::npos) << error;
  EXPECT_DOUBLE_EQ(config.centre_row, TorsoPositionConfig::__getDefault__().centre_row);
}
}  // namespace
}  // namespace torso_tracker

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
