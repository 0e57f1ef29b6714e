/// @file
/// GKC_ASSERT for programming errors in hot paths; compiled out under NDEBUG.
#pragma once

#include <cstdio>
#include <cstdlib>

#ifdef NDEBUG
#define GKC_ASSERT(expr, msg) ((void)0)
#else
#define GKC_ASSERT(expr, msg)                                                              \
  ((expr) ? (void)0                                                                        \
          : (std::fprintf(stderr, "%s:%d: GKC_ASSERT(%s) failed: %s\n", __FILE__, __LINE__, \
                          #expr, msg),                                                     \
             std::abort()))
#endif
