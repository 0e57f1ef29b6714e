/// @file
/// Umbrella header of gkc/gp: covariance functions, GP likelihood, GPLVM / BC-GPLVM / GPDM /
/// B-GPDM / LL-GPDM models, learners, local learning, prediction, inference, serialisation.
#pragma once

#include "gp/inference.hpp"
#include "gp/kernels.hpp"
#include "gp/learn.hpp"
#include "gp/likelihood.hpp"
#include "gp/local_learning.hpp"
#include "gp/manifold_prior.hpp"
#include "gp/model.hpp"
#include "gp/predict.hpp"
#include "gp/serialize.hpp"
#include "gp/topology_prior.hpp"
