// A built-in 5x7 bitmap font and the HUD layout, for text drawn without font libraries.
// Pure data and layout: no OpenGL.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "sim/scene.h"

namespace naowalk::render {

inline constexpr int kGlyphWidth = 5;    // font cells per glyph row
inline constexpr int kGlyphHeight = 7;   // glyph rows
inline constexpr int kGlyphAdvance = 6;  // cells from one glyph to the next (1 blank column)

// Seven rows, top first; bit 4 of a row is its leftmost cell, bit 0 its rightmost.
using Glyph = std::array<uint8_t, kGlyphHeight>;

// The glyph of `c`: digits, letters (lower case drawn as upper case), space and
// . , : - + = / % ( ) _ ?; any other character is drawn as '?'.
const Glyph& GlyphFor(char c);

// True if `c` has its own glyph (GlyphFor(c) is not the '?' fallback, or c is '?').
bool HasGlyph(char c);

// HUD layout in image pixels (x right, y down from the top-left corner): the text's
// top-left font cell starts at (kHudOriginPx, kHudOriginPx) and each font cell is a
// HudCellPx(height) square: 1 px below 360 px of image height, 2 px below 720, and so on.
inline constexpr int kHudOriginPx = 8;
int HudCellPx(int image_height);

// The HUD line for `scene`, e.g. "T 1.24 S  VX(1S) 0.82 M/S  PHASE SingleSupport": time, the
// overlay's forward speed with its averaging window (none shown for a window of 0) and phase.
std::string HudText(const naowalk::sim::SceneSnapshot& scene);

}  // namespace naowalk::render
