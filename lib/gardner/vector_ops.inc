// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// The vector type and its few helpers that the library's instruction-set
// kernels (texture_packet_kernel.inc, texture_sidebands_kernel.inc) share,
// included by each kernel inside its instruction set's namespace
// (isa_builds.inc).

// GARDNER_VECTOR_BYTES, set before each inclusion: the register width, 16,
// 32 or 64 bytes.
typedef double vd __attribute__((vector_size(GARDNER_VECTOR_BYTES)));
typedef decltype(vd {} < vd {}) vm;  ///< lane masks: all ones or zero
constexpr int kVectorLanes = GARDNER_VECTOR_BYTES / sizeof(double);

#ifndef GARDNER_VINLINE
#    define GARDNER_VINLINE static inline __attribute__((always_inline))
#endif

GARDNER_VINLINE vd
splat(double s)
{
    vd v;
    for (int l = 0; l < kVectorLanes; ++l)
        v[l] = s;
    return v;
}

GARDNER_VINLINE vd
load(const double* p)
{
    vd v;
    __builtin_memcpy(&v, p, sizeof(v));
    return v;
}

GARDNER_VINLINE void
store(double* p, vd v)
{
    __builtin_memcpy(p, &v, sizeof(v));
}

GARDNER_VINLINE vd
vabs(vd v)
{
    return (vd)((vm)v & 0x7fffffffffffffffLL);
}

GARDNER_VINLINE bool
any(vm m)
{
    long long a = 0;
    for (int l = 0; l < kVectorLanes; ++l)
        a |= m[l];
    return a != 0;
}
