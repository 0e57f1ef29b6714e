/// @file
/// Umbrella for motion data: mocap skeleton, forward kinematics, gait vectors, cycles, diversification, walker, articulated bridge.
#pragma once

#include <gkc/mocap/cmu.hpp>
#include <gkc/mocap/cycles.hpp>
#include <gkc/mocap/diversify.hpp>
#include <gkc/mocap/forward_kinematics.hpp>
#include <gkc/mocap/gait.hpp>
#include <gkc/mocap/skeleton.hpp>
#include <gkc/mocap/stick_figure.hpp>
#include <gkc/mocap/to_articulated.hpp>
#include <gkc/mocap/walker.hpp>
