#pragma once
/// @file font.h
/// @brief The bitmap font of the labels render.cpp draws into its pictures.

#include <array>

namespace sealdec {

/// A 5×7 bitmap font: upper-case letters, digits and a little punctuation. Each row is five
/// characters, '#' for a pixel set.
struct Glyph {
  char c;
  std::array<const char*, 7> rows;
};
/// The glyph of `c` (lower case drawn as upper case), or nullptr for a character the font
/// does not have (drawn as a space).
const Glyph* glyphOf(char c);

}  // namespace sealdec
