/// @file
/// Umbrella header of gkc/skeleton: quaternion joints, skeleton trees, pose vectors, forward kinematics.
#pragma once

#include "skeleton/forward_kinematics.hpp"
#include "skeleton/pose.hpp"
#include "skeleton/quaternion.hpp"
#include "skeleton/skeleton.hpp"
#include "skeleton/text_format.hpp"
