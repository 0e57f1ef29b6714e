/// @file
/// Umbrella header of gkc/render: synthetic depth sequences of an articulated body or hand
/// (camera, ray-cast ellipsoids/capsules/planes, noise model, rigs, procedural motions).
#pragma once

#include "render/camera.hpp"
#include "render/motion.hpp"
#include "render/noise.hpp"
#include "render/random.hpp"
#include "render/raycast.hpp"
#include "render/rig.hpp"
#include "render/scene.hpp"
#include "render/sequence.hpp"
