#pragma once
// What sealdec-tetgen (core/worker/tetgen_worker.cpp) and tetrahedralize() send each
// other over a socket: plain arrays, native byte order (both ends are this build).
//
//   request: kRequestTag, u32 flags (kUnsortedInsertion), u32 switch length, the
//            switches, u64 points, 3 doubles each, u64 faces, 3 u32 each.
//   reply:   kReplyTag, i32 status (0, or the code TetGen threw), and when 0: u64 points,
//            3 doubles each, u64 tets, i32 corners per tet, the corners, 4 i32 neighbours
//            per tet (−1 where there is none).

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <sys/socket.h>
#include <unistd.h>

namespace sealdec::tetgen_protocol {

inline constexpr char kRequestTag[8] = {'S', 'D', 'T', 'G', 'R', 'Q', '0', '1'};
inline constexpr char kReplyTag[8] = {'S', 'D', 'T', 'G', 'R', 'P', '0', '1'};
/// Request flag: insert the points in TetGen's random order instead of along a Hilbert
/// curve (tetgenbehavior::brio_hilbert = 0), for a second try at an input the sorted
/// insertion crashed on.
inline constexpr std::uint32_t kUnsortedInsertion = 1;
/// The worker's file name, beside the OpenVDB module.
inline constexpr const char* kWorkerName = "sealdec-tetgen";

/// Reads exactly `bytes` (false at end of stream or on an error).
inline bool readAll(int fd, void* data, std::size_t bytes) {
  auto* p = static_cast<char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::read(fd, p, bytes);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    bytes -= static_cast<std::size_t>(n);
  }
  return true;
}

/// Writes all `bytes` to a socket, without SIGPIPE when the other end has gone.
inline bool writeAll(int fd, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::send(fd, p, bytes, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    bytes -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace sealdec::tetgen_protocol
