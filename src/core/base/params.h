// Parameter declarations: every parameter of every component is declared once, here in a
// ParamSpec table (name, SI unit, default, allowed range, meaning). That one table drives strict
// parsing, validation, `ahc params` and the attribute tables in plugin/README.md.
#ifndef AHC_CORE_BASE_PARAMS_H_
#define AHC_CORE_BASE_PARAMS_H_

#include <cstdint>
#include <fstream>
#include <istream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ahc {

// Bad configuration: the message names the field, the value and the allowed range.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ParamKind { kReal, kInteger, kChoice, kText };

struct ParamSpec {
  std::string_view name;
  std::string_view unit;  // SI; "1" for dimensionless, "" for text and choices
  ParamKind kind;
  double default_value;   // real and integer
  double min;             // inclusive bounds, real and integer
  double max;
  std::string_view default_text;  // choice and text
  std::string_view choices;       // "a|b|c" for kChoice
  std::string_view meaning;
  bool required = false;  // no default: the model must give it
};

constexpr ParamSpec Real(std::string_view name, std::string_view unit, double def, double min,
                         double max, std::string_view meaning) {
  return {name, unit, ParamKind::kReal, def, min, max, "", "", meaning, false};
}
constexpr ParamSpec RequiredReal(std::string_view name, std::string_view unit, double min,
                                 double max, std::string_view meaning) {
  return {name, unit, ParamKind::kReal, 0.0, min, max, "", "", meaning, true};
}
constexpr ParamSpec Integer(std::string_view name, double def, double min, double max,
                            std::string_view meaning) {
  return {name, "1", ParamKind::kInteger, def, min, max, "", "", meaning, false};
}
constexpr ParamSpec Choice(std::string_view name, std::string_view def, std::string_view choices,
                           std::string_view meaning) {
  return {name, "", ParamKind::kChoice, 0, 0, 0, def, choices, meaning, false};
}
constexpr ParamSpec Text(std::string_view name, std::string_view def, std::string_view meaning) {
  return {name, "", ParamKind::kText, 0, 0, 0, def, "", meaning, false};
}

// Strict number parsing: the whole string (surrounding blanks allowed) must be one finite
// number; "2.0x", "", "nan", "1e999" are rejected.
bool ParseReal(std::string_view text, double* value);
bool ParseInteger(std::string_view text, int64_t* value);
// Why ParseReal refused `text`, for a message: "not a number", "not finite (...)", or "below the
// smallest normal double (...)" for a denormal such as 1e-310.
std::string WhyNotReal(std::string_view text);

// "[0, 20] m" style description of what a spec allows.
std::string AllowedRange(const ParamSpec& spec);
// The default as text ("required" when there is none).
std::string DefaultText(const ParamSpec& spec);
// A number formatted the shortest way that reads back to the same double.
std::string FormatNumber(double value);
// A computed figure for a message, to `digits` significant digits (a value the user gave is
// echoed with FormatNumber, exactly).
std::string FormatFigure(double value, int digits = 4);

// Values of one table. Built with the defaults; Set() parses and validates one value.
class ParamSet {
 public:
  // prefix is prepended to names in messages, e.g. "sea." or "ahc.cable attribute ".
  ParamSet(std::span<const ParamSpec> specs, std::string prefix);

  // Throws ConfigError naming prefix+name, the value and the allowed range.
  void Set(std::string_view name, std::string_view text);
  bool Has(std::string_view name) const;  // declared in the table
  bool IsSet(std::string_view name) const;
  // Throws ConfigError for every required parameter not given.
  void CheckRequired() const;

  double Real(std::string_view name) const;
  int64_t Integer(std::string_view name) const;
  const std::string& Text(std::string_view name) const;  // choice or text
  std::string ValueText(std::string_view name) const;    // any kind, as text

  std::span<const ParamSpec> specs() const { return specs_; }
  const std::string& prefix() const { return prefix_; }

 private:
  int Index(std::string_view name) const;  // throws std::logic_error for undeclared names

  std::span<const ParamSpec> specs_;
  std::string prefix_;
  std::vector<double> numbers_;
  std::vector<std::string> texts_;
  std::vector<bool> given_;
};

// A check that combines parameters (e.g. rod < bore). Throws ConfigError with the message.
[[noreturn]] void FailConfig(const std::string& message);

// An input file is read only when it is a regular file of at most max_bytes: a folder, a device
// (/dev/zero), a pipe or an oversized file is refused by name instead of read without end.
// `what` names it in the message ("scenario \"x.yaml\"", "sea.file = \"...\"").
// `looked_for` (the resolved path, where it differs from the one given) follows the problem.
void RequireInputFile(const std::string& path, const std::string& what,
                      uintmax_t max_bytes = uintmax_t{256} << 20,
                      const std::string& looked_for = "");
// RequireInputFile, then the file opened for reading ("what \"path\": cannot be opened" else).
std::ifstream OpenInputFile(const std::string& path, const std::string& what,
                            uintmax_t max_bytes);
// The next line of a CSV that holds something (a trailing CR removed; blank lines and # comments
// skipped), counting lines in *number; false at the end.
bool NextCsvLine(std::istream& in, std::string* line, int* number);
// A CSV header line without its blanks, for comparing with the expected one.
std::string WithoutBlanks(const std::string& line);
inline constexpr uintmax_t kMaxScenarioBytes = uintmax_t{16} << 20;  // scenario, campaign, MJCF
inline constexpr uintmax_t kMaxRecordBytes = uintmax_t{4} << 30;     // t,z records, run CSVs

}  // namespace ahc

#endif  // AHC_CORE_BASE_PARAMS_H_
