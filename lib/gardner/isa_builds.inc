// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// Private to the library: builds the kernel file GARDNER_ISA_KERNEL (a
// quoted file name) three times, in namespaces sse2, avx2 and avx512, each
// for its instruction set and with GARDNER_VECTOR_BYTES its vector width
// (16, 32, 64).  PacketIsa (texture.h) names the three; the kernels are
// chosen at run time by packet_isa_resolve().  Every build performs the
// same IEEE operations (no contraction into FMA: lib/CMakeLists.txt), so
// the instruction set changes no bit.

// The kernels pass vectors wider than the baseline ABI's registers between
// always-inlined functions only (the warning comes at the end of the
// including file, so it stays off to the end).
#pragma GCC diagnostic ignored "-Wpsabi"

namespace sse2 {
#define GARDNER_VECTOR_BYTES 16
#include GARDNER_ISA_KERNEL
#undef GARDNER_VECTOR_BYTES
}  // namespace sse2

#if defined(__clang__)
#    pragma clang attribute push(__attribute__((target("avx2"))), \
                                 apply_to = function)
#else
#    pragma GCC push_options
#    pragma GCC target("avx2")
#endif
namespace avx2 {
#define GARDNER_VECTOR_BYTES 32
#include GARDNER_ISA_KERNEL
#undef GARDNER_VECTOR_BYTES
}  // namespace avx2
#if defined(__clang__)
#    pragma clang attribute pop
#else
#    pragma GCC pop_options
#endif

#if defined(__clang__)
#    pragma clang attribute push(__attribute__((target("avx512f"))), \
                                 apply_to = function)
#else
#    pragma GCC push_options
#    pragma GCC target("avx512f")
#endif
namespace avx512 {
#define GARDNER_VECTOR_BYTES 64
#include GARDNER_ISA_KERNEL
#undef GARDNER_VECTOR_BYTES
}  // namespace avx512
#if defined(__clang__)
#    pragma clang attribute pop
#else
#    pragma GCC pop_options
#endif
