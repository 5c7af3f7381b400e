// What the app writes. Every output file is written to a temporary name beside it
// (NAME.partial) and renamed into place only once complete and flushed, every write checked: a
// failed write (a full disk, a read-only folder, /dev/full) leaves no half file that looks whole
// and throws OutputError naming the path and the OS's reason, which `ahc` exits 4 with. A path
// that is not a regular file (a device such as /dev/full or /dev/null, a pipe) is written in
// place, still checked.
//
// Run folders (ahc run --out DIR) carry a marker of their own, DIR/.ahc_run: the tool removes
// the stale outputs of an earlier run only from a folder that has it, and refuses to write into
// an existing folder that holds anything else without it; an input is never an output.
#ifndef AHC_APP_OUTPUT_H_
#define AHC_APP_OUTPUT_H_

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ahc::app {

// An output could not be written: the message names the path and the OS error.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// Throws OutputError: `what` on `path`, with errno's text (the value of errno at the call).
[[noreturn]] void FailOutput(const std::filesystem::path& path, const std::string& what);

class OutputFile {
 public:
  // Opens path's temporary (throws OutputError). binary: no text translation (same on Linux).
  explicit OutputFile(std::filesystem::path path);
  ~OutputFile();  // not committed: the temporary is removed, the path left as it was
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void Write(std::string_view text);
  // printf-style; every call checked.
  void Printf(const char* format, ...) __attribute__((format(printf, 2, 3)));
  // The underlying stream, for libraries that write to a FILE* (libpng); Commit checks it.
  std::FILE* stream() { return f_; }
  // Flushes, closes and renames into place; throws OutputError (the temporary removed).
  void Commit();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_, temp_;
  std::FILE* f_ = nullptr;
  bool in_place_ = false;
};

// Creates an output folder (and its parents) where it is missing (throws OutputError).
void MakeOutputFolder(const std::filesystem::path& dir);

// The whole text, written as OutputFile does.
void WriteOutputFile(const std::filesystem::path& path, std::string_view text);

// Refuses (ConfigError) an output path that is, or a folder that holds, one of the inputs
// (label, path): a run, a study or a prediction never writes over what it reads.
void RequireNotAnInput(const std::filesystem::path& output, const std::string& flag,
                       const std::vector<std::pair<std::string, std::string>>& inputs);

// Makes `dir` a run folder: creates it (or takes an empty one, or one with the marker), writes
// the marker, and removes the outputs an earlier run left there (`stale`, names relative to
// dir). Throws OutputError for a folder that exists with other content and no marker, naming
// what is there.
void PrepareRunFolder(const std::filesystem::path& dir, const std::vector<std::string>& stale);
inline constexpr char kRunMarker[] = ".ahc_run";

}  // namespace ahc::app

#endif  // AHC_APP_OUTPUT_H_
