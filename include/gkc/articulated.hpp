/// @file
/// Umbrella header of gkc/articulated: Gaussian models bound to skeletons, posing, AGKC + pose gradient, presets.
#pragma once

#include "articulated/correlation.hpp"
#include "articulated/model.hpp"
#include "articulated/posing.hpp"
#include "articulated/presets.hpp"
