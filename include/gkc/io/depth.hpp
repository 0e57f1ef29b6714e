/// @file
/// Umbrella header of gkc's depth/point-cloud file formats: PLY, PCD, 16-bit PNG depth, depth
/// sequences (link gkc::io for PNG and LZF support).
#pragma once

#include "depth_sequence.hpp"
#include "pcd.hpp"
#include "ply.hpp"
#include "png_depth.hpp"
