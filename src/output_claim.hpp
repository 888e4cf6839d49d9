// A run's claim on its output RUN.h5 and the files beside it (RUN.checkpoint.h5, RUN.xdmf): one
// process owns them, and a run never replaces a file it did not write (docs/reliability.md).
#pragma once
#include <string>

namespace flotsam {

// An advisory lock on RUN.lock, held for the process's life: an open-file-description lock (fcntl
// F_OFD_SETLK), which Linux also takes on NFS (through the NFS lock protocol). The file says which
// process holds it; a second claim is refused with that process's id and host. The kernel releases the
// lock when the process ends, however it ends.
class OutputLock {
 public:
  explicit OutputLock(const std::string& output_path);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_;
};

std::string lock_path(const std::string& output_path);  // RUN.h5 -> RUN.lock

// Before a new run writes its output: each file it would replace (the output, its checkpoint and its
// XDMF sidecar) must be one flotsam wrote, and is replaced only with `overwrite` (the old checkpoint
// is then removed, so that no later --resume takes it). Throws a message naming the file and the flag.
void claim_new_output(const std::string& output_path, bool overwrite);

// True if the file is an HDF5 file with the root attributes every flotsam output has.
bool is_flotsam_output(const std::string& path);

}  // namespace flotsam
