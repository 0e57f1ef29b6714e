/// @file
/// Umbrella for the motion-capture file formats: ASF, AMC, BVH and channel/position CSV.
#pragma once

#include <gkc/io/amc.hpp>
#include <gkc/io/asf.hpp>
#include <gkc/io/bvh.hpp>
#include <gkc/io/mocap_csv.hpp>
