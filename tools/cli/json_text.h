#pragma once
// JSON text for the CLI's outputs. Paths and messages are bytes from the file system, which
// need not be UTF-8 (a file name in another encoding): such bytes become U+FFFD rather
// than an exception at the end of a finished run.

#include <nlohmann/json.hpp>
#include <string>

namespace sealdec::cli {

inline std::string jsonText(const nlohmann::json& j, int indent = -1) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace sealdec::cli
