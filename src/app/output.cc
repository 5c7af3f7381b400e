#include "src/app/output.h"

#include <cerrno>
#include <cstdarg>
#include <cstring>
#include <fstream>

#include "src/core/base/params.h"

namespace ahc::app {

namespace fs = std::filesystem;

void FailOutput(const fs::path& path, const std::string& what) {
  const int error = errno;
  throw OutputError("cannot write \"" + path.string() + "\": " + what +
                    (error ? std::string(": ") + std::strerror(error) : std::string()));
}

OutputFile::OutputFile(fs::path path) : path_(std::move(path)) {
  std::error_code ec;
  // A device or a pipe (/dev/full, /dev/stdout) is written in place: no rename onto it.
  in_place_ = fs::exists(path_, ec) && !fs::is_regular_file(path_, ec);
  temp_ = in_place_ ? path_ : fs::path(path_.string() + ".partial");
  errno = 0;
  f_ = std::fopen(temp_.c_str(), "wb");
  if (!f_) FailOutput(temp_, "cannot be created");
}

OutputFile::~OutputFile() {
  if (!f_) return;
  std::fclose(f_);
  if (!in_place_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void OutputFile::Write(std::string_view text) {
  errno = 0;
  if (std::fwrite(text.data(), 1, text.size(), f_) != text.size()) FailOutput(temp_, "write");
}

void OutputFile::Printf(const char* format, ...) {
  va_list args;
  va_start(args, format);
  errno = 0;
  const int n = std::vfprintf(f_, format, args);
  va_end(args);
  if (n < 0) FailOutput(temp_, "write");
}

void OutputFile::Commit() {
  errno = 0;
  const bool flushed = std::fflush(f_) == 0 && !std::ferror(f_);
  const int saved = errno;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (!flushed || !closed) {
    errno = saved ? saved : errno;
    const std::string why = flushed ? "close" : "write";
    if (!in_place_) {
      const int e = errno;
      std::error_code ec;
      fs::remove(temp_, ec);
      errno = e;
    }
    FailOutput(temp_, why);
  }
  if (in_place_) return;
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) {
    fs::remove(temp_, ec);
    throw OutputError("cannot write \"" + path_.string() + "\": rename from its temporary: " +
                      ec.message());
  }
}

void MakeOutputFolder(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return;
  fs::create_directories(dir, ec);
  if (ec) {
    errno = ec.value();
    FailOutput(dir, "the folder cannot be created");
  }
}

void WriteOutputFile(const fs::path& path, std::string_view text) {
  OutputFile f(path);
  f.Write(text);
  f.Commit();
}

void RequireNotAnInput(const fs::path& output, const std::string& flag,
                       const std::vector<std::pair<std::string, std::string>>& inputs) {
  std::error_code ec;
  const fs::path out = fs::weakly_canonical(fs::absolute(output), ec);
  for (const auto& [label, path] : inputs) {
    if (path.empty()) continue;
    const fs::path in = fs::weakly_canonical(fs::absolute(path), ec);
    const auto [o, i] = std::mismatch(out.begin(), out.end(), in.begin(), in.end());
    if (o == out.end()) {  // the output is the input, or a folder above it
      FailConfig(flag + " \"" + output.string() + "\": " +
                 (i == in.end() ? "is" : "holds") + " the " + label + " \"" + path +
                 "\"; what is written there could overwrite it; give another path");
    }
  }
}

void PrepareRunFolder(const fs::path& dir, const std::vector<std::string>& stale) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    errno = ENOTDIR;
    FailOutput(dir, "is not a folder");
  }
  if (fs::is_directory(dir, ec) && !fs::exists(dir / kRunMarker, ec)) {
    std::string held;
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (n++ < 3) held += (held.empty() ? "" : ", ") + e.path().filename().string();
    }
    if (n > 0) {
      throw OutputError("--out \"" + dir.string() + "\": the folder holds files this tool did "
                        "not write (" + held + (n > 3 ? ", ..." : "") + ") and no run marker (" +
                        kRunMarker + "); give a new or empty folder, or an earlier run's");
    }
  }
  fs::create_directories(dir, ec);
  if (ec) {
    errno = ec.value();
    FailOutput(dir, "the folder cannot be created");
  }
  WriteOutputFile(dir / kRunMarker, "a run folder of ahc: its outputs may be replaced by ahc\n");
  for (const std::string& name : stale) {
    fs::remove_all(dir / name, ec);
    if (ec) {
      errno = ec.value();
      FailOutput(dir / name, "an earlier run's output cannot be removed");
    }
  }
}

}  // namespace ahc::app
