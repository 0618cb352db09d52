#include "memory_limit.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

namespace sealdec::cli {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// The number in a cgroup limit file, or nothing for "max", a missing file or junk.
std::optional<std::uint64_t> readLimitFile(const fs::path& file) {
  std::ifstream in(file);
  std::string text;
  if (!(in >> text) || text == "max") return std::nullopt;
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

/// The lowest limit in `file` over the process's control group and its ancestors below
/// `mount`. Inside a cgroup namespace (containers) /proc/self/cgroup may name a path that
/// is not under the mount, whose root then is the process's own group; so the mount's root
/// is read too.
std::optional<std::uint64_t> lowestLimit(const fs::path& mount, const std::string& groupPath, const char* file) {
  std::optional<std::uint64_t> lowest;
  auto consider = [&](const fs::path& dir) {
    if (const auto limit = readLimitFile(dir / file)) lowest = lowest ? std::min(*lowest, *limit) : *limit;
  };
  fs::path relative = fs::path(groupPath).relative_path();
  while (!relative.empty()) {
    consider(mount / relative);
    relative = relative.parent_path();
  }
  consider(mount);
  return lowest;
}

/// The control group's memory limit (v2 unified hierarchy, else v1's memory controller).
std::optional<std::uint64_t> cgroupMemoryLimit() {
  std::ifstream in("/proc/self/cgroup");
  std::string line, unifiedPath, memoryPath;
  bool haveUnified = false, haveMemory = false;
  // Lines are "id:controllers:path"; v2's is "0::path", v1's memory line lists "memory".
  while (std::getline(in, line)) {
    const auto first = line.find(':'), second = line.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    const std::string controllers = line.substr(first + 1, second - first - 1), path = line.substr(second + 1);
    if (controllers.empty()) {
      unifiedPath = path;
      haveUnified = true;
    }
    std::size_t start = 0;
    while (start <= controllers.size()) {
      const auto end = std::min(controllers.find(',', start), controllers.size());
      if (controllers.compare(start, end - start, "memory") == 0) {
        memoryPath = path;
        haveMemory = true;
      }
      start = end + 1;
    }
  }
  std::optional<std::uint64_t> limit;
  if (haveUnified || !in.is_open()) limit = lowestLimit("/sys/fs/cgroup", unifiedPath, "memory.max");
  if (!limit && (haveMemory || !in.is_open()))
    limit = lowestLimit("/sys/fs/cgroup/memory", memoryPath, "memory.limit_in_bytes");
  return limit;
}

}  // namespace

std::optional<std::uint64_t> parseMemorySize(const std::string& text) {
  const std::string s = lower(text);
  if (s == "none") return 0;
  std::size_t digits = 0;
  while (digits < s.size() && (std::isdigit(static_cast<unsigned char>(s[digits])) || s[digits] == '.')) ++digits;
  if (digits == 0) return std::nullopt;
  double value = 0;
  const auto [end, error] = std::from_chars(s.data(), s.data() + digits, value);
  if (error != std::errc() || end != s.data() + digits || !(value >= 0)) return std::nullopt;
  std::string suffix = s.substr(digits);
  if (suffix.size() > 1 && suffix.ends_with("ib"))
    suffix.resize(suffix.size() - 2);
  else if (suffix.size() > 1 && suffix.back() == 'b')
    suffix.pop_back();
  double unit = 1;
  if (suffix == "k")
    unit = 1024.0;
  else if (suffix == "m")
    unit = 1024.0 * 1024;
  else if (suffix == "g")
    unit = 1024.0 * 1024 * 1024;
  else if (suffix == "t")
    unit = 1024.0 * 1024 * 1024 * 1024;
  else if (!suffix.empty() && suffix != "b")
    return std::nullopt;
  // A byte count has no fraction; 1.5G is fine, 1.5 bytes is not.
  if (unit == 1 && value != std::floor(value)) return std::nullopt;
  const double bytes = std::floor(value * unit);
  if (bytes >= 18e18) return std::nullopt;  // beyond 2^64
  return static_cast<std::uint64_t>(bytes);
}

std::uint64_t machineMemoryBytes() {
  std::uint64_t physical = 0;
  const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && pageSize > 0) physical = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(pageSize);
  const std::optional<std::uint64_t> group = cgroupMemoryLimit();
  if (group && *group > 0 && (physical == 0 || *group < physical)) return *group;
  return physical;
}

}  // namespace sealdec::cli
