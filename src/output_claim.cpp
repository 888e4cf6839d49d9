#include "output_claim.hpp"

#include <H5Cpp.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "checkpoint.hpp"

namespace flotsam {

namespace fs = std::filesystem;

namespace {
std::string host_name() {
  char h[256] = {};
  if (gethostname(h, sizeof h - 1) != 0) return "?";
  return h;
}

std::string read_all(int fd) {
  std::string text;
  char buf[256];
  ::lseek(fd, 0, SEEK_SET);
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(n));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\0')) text.pop_back();
  return text;
}

std::string sidecar(const std::string& output_path, const char* extension) {
  fs::path p(output_path);
  p.replace_extension(extension);
  return p.string();
}

// An HDF5 file opened to look at, without changing it: SWMR reading also opens a killed run's file.
bool hdf5_with(const std::string& path, const char* object, bool attribute) {
  H5::Exception::dontPrint();
  if (H5Fis_hdf5(path.c_str()) <= 0) return false;
  for (const unsigned flags : {H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, static_cast<unsigned>(H5F_ACC_RDONLY)}) {
    try {
      H5::FileAccPropList fapl;
      fapl.setLibverBounds(H5F_LIBVER_EARLIEST, H5F_LIBVER_LATEST);
      H5::H5File f(path, flags, H5::FileCreatPropList::DEFAULT, fapl);
      return attribute ? f.attrExists(object) : H5Lexists(f.getId(), object, H5P_DEFAULT) > 0;
    } catch (const H5::Exception&) {
    }
  }
  return false;
}

bool is_flotsam_checkpoint(const std::string& path) {
  H5::Exception::dontPrint();
  if (H5Fis_hdf5(path.c_str()) <= 0) return false;
  try {
    H5::H5File f(path, H5F_ACC_RDONLY);
    return H5Lexists(f.getId(), "texts", H5P_DEFAULT) > 0 && H5Lexists(f.getId(), "texts/scene", H5P_DEFAULT) > 0;
  } catch (const H5::Exception&) {
    return false;
  }
}

// The sidecar flotsam writes: XDMF whose data items point into the frames of an HDF5 file
bool is_flotsam_xdmf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head.rfind("<?xml", 0) == 0 && head.find("<Xdmf") != std::string::npos &&
         (head.find(":/frames/") != std::string::npos || head.find("</Domain>") != std::string::npos);
}
}  // namespace

std::string lock_path(const std::string& output_path) {
  const std::string p = sidecar(output_path, ".lock");
  return p == output_path ? output_path + ".lock" : p;
}

OutputLock::OutputLock(const std::string& output_path) : path_(lock_path(output_path)) {
  // Open, lock, and make sure the file locked is still the one at the path: a holder removes it as it
  // lets go, and a claim that opened it just before must then take the new one.
  for (;;) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw std::runtime_error(fmt::format("output {}: cannot make its lock file {} ({})", output_path, path_,
                                           std::strerror(errno)));
    struct flock whole {};
    whole.l_type = F_WRLCK;
    whole.l_whence = SEEK_SET;
    if (::fcntl(fd_, F_OFD_SETLK, &whole) != 0) {
      const int err = errno;
      const std::string holder = read_all(fd_);
      ::close(fd_);
      fd_ = -1;
      if (err == EAGAIN || err == EACCES)
        throw std::runtime_error(fmt::format(
            "output {}: another flotsam process is writing it ({}; its lock is {}); wait for it to end, stop it, or "
            "write elsewhere (-o)",
            output_path, holder.empty() ? "it has not said which yet" : holder, path_));
      throw std::runtime_error(fmt::format("output {}: cannot lock {} ({}); its file system takes no locks, so flotsam "
                                           "cannot keep a second run off this output: write it elsewhere (-o)",
                                           output_path, path_, std::strerror(err)));
    }
    struct stat held {}, now {};
    if (::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &now) == 0 && held.st_ino == now.st_ino &&
        held.st_dev == now.st_dev)
      break;
    ::close(fd_);
  }
  // Best effort: without its text the lock still holds, and a second claim is refused without the holder's id.
  const std::string text = fmt::format("process {} on {}\n", ::getpid(), host_name());
  [[maybe_unused]] const bool said =
      ::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, text.data(), text.size(), 0) == static_cast<ssize_t>(text.size());
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still held: see the constructor
  ::close(fd_);
}

bool is_flotsam_output(const std::string& path) {
  return hdf5_with(path, "program_version", true) && hdf5_with(path, "scene", true);
}

void claim_new_output(const std::string& output_path, bool overwrite) {
  const std::string checkpoint = checkpoint_path(output_path), xdmf = sidecar(output_path, ".xdmf");
  for (const std::string& p : {checkpoint, xdmf, lock_path(output_path)})
    if (fs::absolute(p) == fs::absolute(output_path))
      throw std::runtime_error(fmt::format("output {}: flotsam writes {} beside it, which is the output itself; give the "
                                           "output another extension (run.h5)",
                                           output_path, p));
  std::error_code ec;
  const auto exists = [&](const std::string& p) { return fs::exists(fs::symlink_status(p, ec)); };
  const auto not_ours = [&](const std::string& p, const std::string& what) {
    throw std::runtime_error(fmt::format("output {}: {} exists and is not {}; flotsam never replaces it, whatever "
                                         "the flags: write elsewhere (-o) or move it",
                                         output_path, p, what));
  };
  if (exists(output_path) && !is_flotsam_output(output_path))
    not_ours(output_path, H5Fis_hdf5(output_path.c_str()) > 0
                              ? "a flotsam output (an HDF5 file without a run's attributes, or one that does not open: "
                                "a killed run's file opens after `flotsam unlock`)"
                              : "a flotsam output (not an HDF5 file)");
  if (exists(checkpoint) && !is_flotsam_checkpoint(checkpoint)) not_ours(checkpoint, "a flotsam checkpoint");
  if (exists(xdmf) && !is_flotsam_xdmf(xdmf)) not_ours(xdmf, "the XDMF sidecar of a flotsam output");
  if (!overwrite) {
    // the sidecar alone is of no use without its output: replaced without asking
    for (const std::string& p : {output_path, checkpoint})
      if (exists(p))
        throw std::runtime_error(fmt::format(
            "output {}: {} exists (a flotsam run's {}); give --overwrite to replace it{}, --resume {} to go on with "
            "that run, or write elsewhere (-o)",
            output_path, p, p == output_path ? "output" : "checkpoint",
            p == output_path && exists(checkpoint) ? " and its checkpoint" : "", output_path));
    return;
  }
  fs::remove(checkpoint, ec);  // the old run's: a --resume of this one must not find it
  if (ec) throw std::runtime_error(fmt::format("output {}: cannot remove the old checkpoint {} ({})", output_path, checkpoint, ec.message()));
}

}  // namespace flotsam
