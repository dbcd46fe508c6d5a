// track_bag: runs the tracker over every image of a bag, a folder of PNGs or a video file, offline (no roscore),
// as fast as possible, and writes the results to a bag (usage: options.cpp; the run: run.cpp; the inputs:
// source.hpp and *_source.cpp; the output: output_bag.hpp).
#include "options.hpp"
#include "run.hpp"

#include <rosbag/exceptions.h>
#include <ros/time.h>

#include <exception>
#include <iostream>
#include <string>

using namespace torso_tracker::track_bag;

int main(int argc, char** argv)
{
  Options opt;
  const std::string arg_error = parseArgs(argc, argv, &opt);
  if (!arg_error.empty())
  {
    std::cerr << "track_bag: error: " << arg_error << "\n\n" << kUsage;
    return 2;
  }
  if (opt.help)
  {
    std::cout << kUsage;
    return 0;
  }
  try
  {
    ros::Time::init();
    return run(opt);
  }
  catch (const rosbag::BagException& e)
  {
    return fail(std::string("bag error: ") + e.what());
  }
  catch (const std::exception& e)
  {
    return fail(e.what());
  }
}
