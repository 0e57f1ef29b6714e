/// @file
/// Umbrella header of gkc/core: kernels, collections, closed-form correlation and gradients.
#pragma once

#include "core/assert.hpp"
#include "core/correlation.hpp"
#include "core/kernel.hpp"
#include "core/kernel_set.hpp"
#include "core/set_correlation.hpp"
