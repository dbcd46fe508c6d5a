#include <torso_tracker/ros/exceptions.hpp>

#include <cv_bridge/cv_bridge.h>
#include <opencv2/core.hpp>

#include <exception>

namespace torso_tracker
{

std::string describeCurrentException()
{
  try
  {
    throw;
  }
  catch (const cv_bridge::Exception& e)
  {
    return std::string("cv_bridge error: ") + e.what();
  }
  catch (const cv::Exception& e)
  {
    return std::string("OpenCV error: ") + e.what();
  }
  catch (const std::exception& e)
  {
    return e.what();
  }
  catch (...)
  {
    return "unknown exception";
  }
}

}  // namespace torso_tracker
