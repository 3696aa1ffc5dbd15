#pragma once
// Checks of numeric command-line values whose failure says what the option takes, e.g.
// "--keyframes: takes a whole number 1-1000, got 'abc'" where CLI11's own checks say
// "Value abc not in range 1 to 1000" or "Could not convert: --keyframes = abc".

#include <CLI/CLI.hpp>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>

namespace exomap::client {

// `text` as a whole number when all of it is one (an optional '-' and up to 18 digits).
inline std::optional<long long> WholeNumber(const std::string& text) {
  const size_t digits = text.rfind('-', 0) == 0 ? 1 : 0;
  if (text.size() <= digits || text.size() - digits > 18 ||
      text.find_first_not_of("0123456789", digits) != std::string::npos) {
    return std::nullopt;
  }
  return std::stoll(text);
}

// `text` as a finite number when all of it is one.
inline std::optional<double> FiniteNumber(const std::string& text) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

// A map version: a whole number >= 0; `zero` says what 0 means. The message is
// "--to: takes a map version number ≥ 0 (0: the empty map), got '-1'".
inline CLI::Validator VersionNumber(const std::string& zero) {
  return CLI::Validator(
      [zero](std::string& text) -> std::string {
        const std::optional<long long> n = WholeNumber(text);
        if (n && *n >= 0) return "";
        return "takes a map version number ≥ 0 (0: " + zero + "), got '" + text + "'";
      },
      "", "VersionNumber");
}

// A whole number in [low, high]: "takes a whole number 1-1000, got '0'".
inline CLI::Validator WholeNumberIn(long long low, long long high) {
  return CLI::Validator(
      [low, high](std::string& text) -> std::string {
        const std::optional<long long> n = WholeNumber(text);
        if (n && *n >= low && *n <= high) return "";
        return "takes a whole number " + std::to_string(low) + "-" + std::to_string(high) +
               ", got '" + text + "'";
      },
      "", "WholeNumberIn");
}

// A number in [low, high]: "takes a number from 0 to 1, got '2'".
inline CLI::Validator NumberIn(double low, double high) {
  return CLI::Validator(
      [low, high](std::string& text) -> std::string {
        const std::optional<double> x = FiniteNumber(text);
        if (x && *x >= low && *x <= high) return "";
        std::ostringstream message;
        message << "takes a number from " << low << " to " << high << ", got '" << text << "'";
        return message.str();
      },
      "", "NumberIn");
}

// A number > 0, e.g. a length or a time: "takes a number > 0 (seconds), got '-1'".
inline CLI::Validator PositiveNumber(const std::string& unit) {
  return CLI::Validator(
      [unit](std::string& text) -> std::string {
        const std::optional<double> x = FiniteNumber(text);
        if (x && *x > 0) return "";
        return "takes a number > 0 (" + unit + "), got '" + text + "'";
      },
      "", "PositiveNumber");
}

// Why an export cannot write `file`, or "" when it can try: `file` is a directory (the message
// suggests `example` inside it), or its folder does not exist. Checked before the call, so
// that the mistake is a usage error and not a failure naming the temporary FILE.partial.
inline std::string OutputFileProblem(const std::string& file, const std::string& example) {
  const std::filesystem::path path(file);
  if (std::filesystem::is_directory(path)) {
    return file + " is a directory; give the file to write, e.g. " + (path / example).string();
  }
  const std::filesystem::path folder = path.parent_path();
  if (!folder.empty() && !std::filesystem::is_directory(folder)) {
    return "cannot write " + file + ": there is no folder " + folder.string() +
           " (create it, or give a file in an existing folder)";
  }
  return "";
}

}  // namespace exomap::client
