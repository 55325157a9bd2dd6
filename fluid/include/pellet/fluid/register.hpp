#pragma once
/// @file register.hpp
/// Registers the fluid models as plugins of kind Fluid ([fluid] model = "..."). A scene
/// without a [fluid] table never reaches this code: no grid, no void fraction, no drag.
#include "pellet/engine/registry.hpp"

namespace pellet::fluid {
void registerFluidPlugins(Registry& registry);
}
