#include "core/base/params.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace ahc {
namespace {

std::string_view Trim(std::string_view s) {
  const char* blanks = " \t\r\n";
  size_t b = s.find_first_not_of(blanks);
  if (b == std::string_view::npos) return {};
  size_t e = s.find_last_not_of(blanks);
  return s.substr(b, e - b + 1);
}

bool InChoices(std::string_view choices, std::string_view value) {
  size_t start = 0;
  while (start <= choices.size()) {
    size_t bar = choices.find('|', start);
    std::string_view c = choices.substr(start, bar == std::string_view::npos ? bar : bar - start);
    if (c == value) return true;
    if (bar == std::string_view::npos) break;
    start = bar + 1;
  }
  return false;
}

}  // namespace

bool ParseReal(std::string_view text, double* value) {
  std::string s(Trim(text));
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

std::string WhyNotReal(std::string_view text) {
  std::string s(Trim(text));
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) return "not a number";
  if (std::isnan(v)) return "not a number (NaN)";
  if (std::isinf(v) || (errno == ERANGE && std::abs(v) > 1)) {
    return "not finite (beyond the largest double, 1.8e308)";
  }
  if (errno == ERANGE) {
    return "below the smallest normal double (2.2e-308), where precision is lost; give 0 or a "
           "larger magnitude";
  }
  return "not a number";
}

bool ParseInteger(std::string_view text, int64_t* value) {
  std::string_view s = Trim(text);
  if (s.empty()) return false;
  int64_t v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return false;
  *value = v;
  return true;
}

std::string FormatNumber(double value) {
  char buf[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof(buf), "%.*g", precision, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

std::string FormatFigure(double value, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, value);
  return buf;
}

std::string AllowedRange(const ParamSpec& spec) {
  switch (spec.kind) {
    case ParamKind::kReal:
    case ParamKind::kInteger: {
      std::string r = spec.kind == ParamKind::kInteger ? "an integer in [" : "[";
      r += FormatNumber(spec.min) + ", " + FormatNumber(spec.max) + "]";
      if (!spec.unit.empty() && spec.unit != "1") r.append(" ").append(spec.unit);
      return r;
    }
    case ParamKind::kChoice:
      return std::string("one of ").append(spec.choices);
    case ParamKind::kText:
      return "any text";
  }
  return "";
}

std::string DefaultText(const ParamSpec& spec) {
  if (spec.required) return "required";
  switch (spec.kind) {
    case ParamKind::kReal:
    case ParamKind::kInteger:
      return FormatNumber(spec.default_value);
    default:
      return std::string(spec.default_text);
  }
}

void FailConfig(const std::string& message) { throw ConfigError(message); }

ParamSet::ParamSet(std::span<const ParamSpec> specs, std::string prefix)
    : specs_(specs), prefix_(std::move(prefix)) {
  numbers_.resize(specs.size());
  texts_.resize(specs.size());
  given_.assign(specs.size(), false);
  for (size_t i = 0; i < specs.size(); ++i) {
    numbers_[i] = specs[i].default_value;
    texts_[i] = std::string(specs[i].default_text);
  }
}

int ParamSet::Index(std::string_view name) const {
  for (size_t i = 0; i < specs_.size(); ++i) {
    if (specs_[i].name == name) return static_cast<int>(i);
  }
  throw std::logic_error("undeclared parameter " + prefix_ + std::string(name));
}

bool ParamSet::Has(std::string_view name) const {
  for (const ParamSpec& s : specs_) {
    if (s.name == name) return true;
  }
  return false;
}

bool ParamSet::IsSet(std::string_view name) const { return given_[Index(name)]; }

void ParamSet::Set(std::string_view name, std::string_view text) {
  if (!Has(name)) {
    std::string known;
    for (const ParamSpec& s : specs_) known += (known.empty() ? "" : ", ") + std::string(s.name);
    FailConfig(prefix_ + std::string(name) + ": unknown key (known: " + known + ")");
  }
  int i = Index(name);
  const ParamSpec& spec = specs_[i];
  std::string shown = prefix_ + std::string(name) + " = \"" + std::string(text) + "\": ";
  std::string allowed = "allowed: " + AllowedRange(spec) + " (" + std::string(spec.meaning) + ")";
  switch (spec.kind) {
    case ParamKind::kReal: {
      double v;
      if (!ParseReal(text, &v)) FailConfig(shown + WhyNotReal(text) + "; " + allowed);
      if (!(v >= spec.min && v <= spec.max)) FailConfig(shown + "out of range; " + allowed);
      numbers_[i] = v;
      break;
    }
    case ParamKind::kInteger: {
      int64_t v;
      if (!ParseInteger(text, &v)) FailConfig(shown + "not an integer; " + allowed);
      if (!(v >= spec.min && v <= spec.max)) FailConfig(shown + "out of range; " + allowed);
      numbers_[i] = static_cast<double>(v);
      break;
    }
    case ParamKind::kChoice: {
      std::string_view v = Trim(text);
      if (!InChoices(spec.choices, v)) FailConfig(shown + "not a valid choice; " + allowed);
      texts_[i] = std::string(v);
      break;
    }
    case ParamKind::kText:
      texts_[i] = std::string(text);
      break;
  }
  given_[i] = true;
}

void ParamSet::CheckRequired() const {
  for (size_t i = 0; i < specs_.size(); ++i) {
    if (specs_[i].required && !given_[i]) {
      FailConfig(prefix_ + std::string(specs_[i].name) + ": required, not given; allowed: " +
                 AllowedRange(specs_[i]) + " (" + std::string(specs_[i].meaning) + ")");
    }
  }
}

double ParamSet::Real(std::string_view name) const { return numbers_[Index(name)]; }

int64_t ParamSet::Integer(std::string_view name) const {
  return static_cast<int64_t>(numbers_[Index(name)]);
}

const std::string& ParamSet::Text(std::string_view name) const { return texts_[Index(name)]; }

std::string ParamSet::ValueText(std::string_view name) const {
  int i = Index(name);
  switch (specs_[i].kind) {
    case ParamKind::kReal:
    case ParamKind::kInteger:
      return FormatNumber(numbers_[i]);
    default:
      return texts_[i];
  }
}

void RequireInputFile(const std::string& path, const std::string& what, uintmax_t max_bytes,
                      const std::string& looked_for) {
  namespace fs = std::filesystem;
  const std::string where = looked_for.empty() ? "" : " (looked for " + looked_for + ")";
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) FailConfig(what + ": file not found" + where);
  if (fs::is_directory(st)) FailConfig(what + ": is a folder, not a file" + where);
  if (!fs::is_regular_file(st)) {
    FailConfig(what + ": is not a regular file (a device, pipe or socket), which could be read "
               "without end; give a file" + where);
  }
  const uintmax_t size = fs::file_size(path, ec);
  if (ec || size > max_bytes) {
    FailConfig(what + ": " + (ec ? std::string("its size cannot be read") :
               std::to_string(size) + " bytes, over the " + std::to_string(max_bytes >> 20) +
               " MiB an input of this kind may have") + where);
  }
}

std::ifstream OpenInputFile(const std::string& path, const std::string& what,
                            uintmax_t max_bytes) {
  RequireInputFile(path, what + " \"" + path + "\"", max_bytes);
  std::ifstream in(path);
  if (!in) FailConfig(what + " \"" + path + "\": cannot be opened");
  return in;
}

bool NextCsvLine(std::istream& in, std::string* line, int* number) {
  while (std::getline(in, *line)) {
    ++*number;
    if (!line->empty() && line->back() == '\r') line->pop_back();
    if (line->find_first_not_of(" \t") != std::string::npos && (*line)[0] != '#') return true;
  }
  return false;
}

std::string WithoutBlanks(const std::string& line) {
  std::string out;
  for (char c : line) {
    if (c != ' ' && c != '\t') out += c;
  }
  return out;
}

}  // namespace ahc
