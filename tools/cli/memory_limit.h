#pragma once
// --max-memory: reading a size from the command line, and the memory this process may use
// when the option is not given.

#include <cstdint>
#include <optional>
#include <string>

namespace sealdec::cli {

/// A byte count as written on the command line: digits with an optional suffix K, M, G
/// or T (binary multiples, any case, optionally followed by "B" or "iB": 512M = 512 MiB),
/// a fraction allowed before a suffix (1.5G); "none" and "0" are 0, which means no limit.
/// Returns nothing for text that is none of these.
std::optional<std::uint64_t> parseMemorySize(const std::string& text);

/// The memory this process may use: the machine's physical memory (sysconf), or the
/// control group's limit when that is lower (cgroup v2 memory.max, or v1
/// memory.limit_in_bytes). 0 when neither can be read, which --max-memory takes as no limit.
std::uint64_t machineMemoryBytes();

}  // namespace sealdec::cli
