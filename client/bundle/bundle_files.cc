// File access and time formatting shared by the bundle reader and writer.

#include <cstdio>
#include <fstream>
#include <system_error>

#include "client/bundle/bundle_internal.h"

namespace exomap::client::internal {
namespace {

// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's algorithm).
int64_t DaysFromCivil(int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<int64_t>(doe) - 719468;
}

void CivilFromDays(int64_t z, int64_t* y, unsigned* m, unsigned* d) {
  z += 719468;
  const int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  *d = doy - (153 * mp + 2) / 5 + 1;
  *m = mp < 10 ? mp + 3 : mp - 9;
  *y = static_cast<int64_t>(yoe) + era * 400 + (*m <= 2);
}

bool IsLeap(int64_t y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

unsigned DaysInMonth(int64_t y, unsigned m) {
  static const unsigned kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && IsLeap(y) ? 29 : kDays[m - 1];
}

// Reads `n` decimal digits at text[*pos]; false when any is not a digit.
bool Digits(const std::string& text, size_t* pos, int n, int* value) {
  *value = 0;
  for (int i = 0; i < n; ++i, ++*pos) {
    if (*pos >= text.size() || text[*pos] < '0' || text[*pos] > '9') return false;
    *value = *value * 10 + (text[*pos] - '0');
  }
  return true;
}

bool Expect(const std::string& text, size_t* pos, char c) {
  if (*pos >= text.size() || text[*pos] != c) return false;
  ++*pos;
  return true;
}

}  // namespace

core::Status RefuseSymlinks(const std::filesystem::path& dir, const std::string& rel) {
  std::filesystem::path at = dir;
  std::filesystem::path inside;
  for (const std::filesystem::path& part : std::filesystem::path(rel)) {
    at /= part;
    inside /= part;
    std::error_code ec;
    if (!std::filesystem::is_symlink(at, ec)) continue;
    const std::filesystem::path target = std::filesystem::read_symlink(at, ec);
    return core::InvalidArgument(inside.generic_string() + ": is a symbolic link (to " +
                                 target.string() +
                                 "); a bundle must hold its files itself, copy them in");
  }
  return core::Status::Ok();
}

bool BundleEntryExists(const std::filesystem::path& dir, const std::string& rel) {
  std::error_code ec;
  return std::filesystem::exists(std::filesystem::symlink_status(dir / rel, ec));
}

core::StatusOr<std::string> ReadBundleFile(const std::filesystem::path& dir,
                                           const std::string& rel) {
  const std::filesystem::path path = dir / rel;
  EXOMAP_RETURN_IF_ERROR(RefuseSymlinks(dir, rel));
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return core::InvalidArgument(rel + ": missing");
  if (!std::filesystem::is_regular_file(path, ec)) {
    return core::InvalidArgument(rel + ": is not a regular file");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return core::InvalidArgument(rel + ": cannot read its size: " + ec.message());
  if (static_cast<int64_t>(size) > kMaxFileBytes) {
    return core::ResourceExhausted(rel + ": " + std::to_string(size) +
                                   " bytes exceed the limit of " + std::to_string(kMaxFileBytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::InvalidArgument(rel + ": cannot open");
  std::string bytes(size, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size)) {
    return core::InvalidArgument(rel + ": read error");
  }
  return bytes;
}

core::Status WriteBundleFile(const std::filesystem::path& dir, const std::string& rel,
                             const std::string& bytes) {
  const std::filesystem::path path = dir / rel;
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  if (ec) return core::InvalidArgument(rel + ": cannot create its folder: " + ec.message());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return core::InvalidArgument(rel + ": cannot open for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return core::InvalidArgument(rel + ": write failed");
  return core::Status::Ok();
}

std::string FormatUtc(int64_t unix_ms) {
  int64_t ms = unix_ms % 1000, secs = unix_ms / 1000;
  if (ms < 0) ms += 1000, secs -= 1;
  int64_t days = secs / 86400, sod = secs % 86400;
  if (sod < 0) sod += 86400, days -= 1;
  int64_t y;
  unsigned m, d;
  CivilFromDays(days, &y, &m, &d);
  char buf[64];
  int n = std::snprintf(buf, sizeof(buf), "%04lld-%02u-%02uT%02d:%02d:%02d", (long long)y, m, d,
                        int(sod / 3600), int(sod / 60 % 60), int(sod % 60));
  if (ms != 0) std::snprintf(buf + n, sizeof(buf) - n, ".%03d", int(ms));
  return std::string(buf) + "Z";
}

bool ParseUtc(const std::string& text, int64_t* unix_ms) {
  size_t pos = 0;
  int year, month, day, hour, minute, second, ms = 0;
  if (!Digits(text, &pos, 4, &year) || !Expect(text, &pos, '-') || !Digits(text, &pos, 2, &month) ||
      !Expect(text, &pos, '-') || !Digits(text, &pos, 2, &day) || !Expect(text, &pos, 'T') ||
      !Digits(text, &pos, 2, &hour) || !Expect(text, &pos, ':') ||
      !Digits(text, &pos, 2, &minute) || !Expect(text, &pos, ':') ||
      !Digits(text, &pos, 2, &second)) {
    return false;
  }
  if (pos < text.size() && text[pos] == '.') {
    ++pos;
    int digits = 0, frac = 0;
    while (pos < text.size() && text[pos] >= '0' && text[pos] <= '9') {
      if (digits < 3) frac = frac * 10 + (text[pos] - '0');
      ++digits, ++pos;
    }
    if (digits == 0) return false;
    for (int i = digits; i < 3; ++i) frac *= 10;
    ms = frac;
  }
  if (pos + 1 != text.size() || text[pos] != 'Z') return false;
  if (month < 1 || month > 12 || day < 1 || day > int(DaysInMonth(year, month)) || hour > 23 ||
      minute > 59 || second > 59) {
    return false;
  }
  int64_t days = DaysFromCivil(year, unsigned(month), unsigned(day));
  *unix_ms = ((days * 24 + hour) * 60 + minute) * int64_t{60000} + second * 1000 + ms;
  return true;
}

std::string FormatDouble(double value) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", value);
  return buf;
}

}  // namespace exomap::client::internal
