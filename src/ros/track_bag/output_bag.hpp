// track_bag's output: a bag that appears under its name only when the run succeeds.
#pragma once

#include <rosbag/bag.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

namespace torso_tracker
{
namespace track_bag
{

// The output bag, written to a temporary file beside --output and renamed over it on success, so a failed run
// leaves no partial bag (--keep-partial: the partial bag is renamed to --output instead). rosbag::Bag's destructor
// closes the file and lets a write error escape (std::terminate), so a Bag whose close() failed is deliberately
// never destroyed (the process ends right after).
class OutputBag
{
public:
  OutputBag(const std::string& path, bool keep_partial) : path_(path), keep_partial_(keep_partial) {}
  OutputBag(const OutputBag&) = delete;
  OutputBag& operator=(const OutputBag&) = delete;
  ~OutputBag() { discard(); }

  // Returns an empty string or why the output cannot be written.
  std::string open()
  {
    struct stat st;
    if (::stat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      return "cannot write output bag '" + path_ + "': " +
             (S_ISDIR(st.st_mode) ? "it is a folder; give a bag file name" :
                                    "not a regular file (a device, FIFO or socket); give a bag file name");
    const std::filesystem::path out(path_);
    const std::string dir = out.has_parent_path() ? out.parent_path().string() : std::string(".");
    std::string name = dir + "/." + out.filename().string() + ".XXXXXX";
    const int fd = ::mkstemp(&name[0]);
    if (fd < 0)
      return "cannot write output bag '" + path_ + "': cannot create a file in '" + dir + "': " + std::strerror(errno);
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd, 0666 & ~mask);
    ::close(fd);
    tmp_ = name;
    bag_ = new rosbag::Bag;
    try
    {
      bag_->open(tmp_, rosbag::bagmode::Write);
    }
    catch (const rosbag::BagException& e)
    {
      // The file header could not be written: close() would fail again, so the Bag is not destroyed.
      ::unlink(tmp_.c_str());
      tmp_.clear();
      bag_ = nullptr;
      return "cannot create output bag '" + path_ + "': " + e.what();
    }
    return std::string();
  }

  rosbag::Bag* bag() { return bag_; }

  // Closes the bag and renames it to --output; returns an empty string or the error.
  std::string commit()
  {
    try
    {
      bag_->close();
    }
    catch (const rosbag::BagException& e)
    {
      return writeError(e);
    }
    delete bag_;
    bag_ = nullptr;
    if (::rename(tmp_.c_str(), path_.c_str()) != 0)
      return "cannot rename '" + tmp_ + "' to '" + path_ + "': " + std::strerror(errno);
    tmp_.clear();
    return std::string();
  }

  // The error line of a failed write.
  std::string writeError(const rosbag::BagException& e) const
  {
    const int err = errno;
    return "cannot write output bag '" + path_ + "': " + e.what() + (err ? std::string(" (") + std::strerror(err) + ")" : "") +
           (keep_partial_ ? "; the partial bag is kept (--keep-partial)" : "; no output written");
  }

private:
  // After a failure: removes the temporary file, or with --keep-partial renames it to --output.
  void discard() noexcept
  {
    if (tmp_.empty())
      return;
    if (keep_partial_)
    {
      try
      {
        if (bag_)
          bag_->close();
        delete bag_;  // closed (or null): safe to destroy
      }
      catch (...)
      {
      }
      bag_ = nullptr;
      if (::rename(tmp_.c_str(), path_.c_str()) == 0)
        std::cerr << "track_bag: the partial output is kept in '" << path_ << "' (--keep-partial)" << std::endl;
    }
    else
      ::unlink(tmp_.c_str());
    tmp_.clear();
  }

  std::string path_, tmp_;
  bool keep_partial_;
  rosbag::Bag* bag_ = nullptr;  ///< owned; leaked after a failed close (see above)
};

}  // namespace track_bag
}  // namespace torso_tracker
