#pragma once
/// @file viewer_script.h
/// @brief The viewer page's JavaScript: viewer.js beside this file, embedded at build time
/// (io/CMakeLists.txt writes it into viewer_script.cpp in the build tree), so that the
/// script is edited, linted and diffed as JavaScript.

namespace sealdec::detail {

/// The text of viewer.js, preceded by a newline.
extern const char* const kViewerScript;

}  // namespace sealdec::detail
