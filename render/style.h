#pragma once
// The colours that more than one part of a picture uses (the map's content and the chrome around
// it); each part keeps its other colours and sizes to itself.

#include "render/colormap.h"

namespace hapsim::render::style {

constexpr Color kBackground{0.93f, 0.93f, 0.92f, 1.0f};
constexpr Color kInk{0.08f, 0.08f, 0.08f, 1.0f};
constexpr Color kWhite{1.0f, 1.0f, 1.0f, 1.0f};

}  // namespace hapsim::render::style
