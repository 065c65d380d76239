// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The platform-independent integer hash that turns a seed into phases
/// (model.md §3).  Only 64-bit unsigned integer arithmetic is used, whose
/// results C++ defines exactly, so every platform draws the same phases.

#include <cstdint>

namespace gardner {

/// The finaliser of SplitMix64 (Steele, Lea, Flood 2014): a bijection on
/// 64-bit integers with full avalanche.
constexpr uint64_t
mix64(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/// Which of a term's four phases is drawn (model.md §3: φx, φy, ψx, ψy).
enum class PhaseSlot : uint64_t { PhiX = 0, PhiY = 1, PsiX = 2, PsiY = 3 };

/// hash(seed, term, slot): h = mix64(seed + γ); h ^= 4·term + slot (term
/// 1-based); result mix64(h + γ), with γ = 0x9e3779b97f4a7c15, the
/// golden-ratio increment of SplitMix64 (added, not xor-ed).
constexpr uint64_t
phase_hash(uint64_t seed, int term, PhaseSlot slot)
{
    uint64_t h = mix64(seed + 0x9e3779b97f4a7c15ull);
    h ^= uint64_t(term) * 4u + uint64_t(slot);
    return mix64(h + 0x9e3779b97f4a7c15ull);
}

/// The top 53 bits of a hash as a fraction of a cycle in [0, 1): the
/// phase in [0, 2π) divided by 2π, exact in double.
constexpr double
hash_to_unit(uint64_t h)
{
    return double(h >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace gardner
