#include "core/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "core/errors.h"

namespace fs = std::filesystem;

namespace pack {

void check_writable(const std::string& path, bool overwrite) {
  std::error_code ec;
  if (!overwrite && fs::exists(path, ec))
    throw OutputError(path + ": exists; pass --force to overwrite it");
  fs::path dir = fs::path(path).parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec))
    throw OutputError(path + ": directory '" + dir.string() + "' does not exist");
}

AtomicFile::AtomicFile(std::string path, bool overwrite) : path_(std::move(path)) {
  check_writable(path_, overwrite);
  temp_ = path_ + ".tmp." + std::to_string(::getpid());
}

AtomicFile::~AtomicFile() {
  if (out_.is_open()) out_.close();
  if (!committed_) std::remove(temp_.c_str());
}

std::ofstream& AtomicFile::stream() {
  if (!out_.is_open()) {
    out_.open(temp_, std::ios::out | std::ios::trunc);
    if (!out_) throw OutputError(temp_ + ": cannot open for writing");
    out_.precision(17);
  }
  return out_;
}

void AtomicFile::commit() {
  if (out_.is_open()) {
    out_.flush();
    const bool ok = static_cast<bool>(out_);
    out_.close();
    if (!ok) throw OutputError(path_ + ": write failed (disk full?)");
  }
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) throw OutputError(path_ + ": cannot rename temporary file into place: " + ec.message());
  committed_ = true;
}

}  // namespace pack
