/// @file
/// Umbrella header of gkc/io: depth/point-cloud formats and motion-capture formats (gkc::io target).
#pragma once

#include "io/depth.hpp"
#include "io/mocap.hpp"
