// One `granular-study run` per output folder at a time.  Two runners on one
// folder would run the same stage twice and interleave its log (seen once:
// a chained run started while the first still ran).  The lock is an flock(2)
// on OUT/run.lock, which the kernel releases when the holder exits, however
// it ends, so a crashed run never leaves the folder locked; the file holds
// the holder's pid for the message, and is removed by the holder.
#pragma once

#include <string>

namespace granular::study {

class FolderLock {
public:
  // Throws std::runtime_error naming the folder and the pid holding it.
  explicit FolderLock(const std::string& folder);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  static constexpr const char* file_name = "run.lock";

private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace granular::study
