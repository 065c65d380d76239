// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

// A 3×3 matrix of the tests' own, so that the tests' rotations and
// quadrics are computed independently of glm's conventions and of the
// library's matrices.

#include <glm/vec3.hpp>

namespace gardner_test {

/// A row-major 3×3 matrix, independent of glm's conventions.
struct M3 {
    double m[3][3];
    glm::dvec3 operator*(const glm::dvec3& v) const
    {
        return { m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
                 m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
                 m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z };
    }
    M3 operator*(const M3& o) const
    {
        M3 r {};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                for (int k = 0; k < 3; ++k)
                    r.m[i][j] += m[i][k] * o.m[k][j];
        return r;
    }
    M3 transposed() const
    {
        M3 r {};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                r.m[i][j] = m[j][i];
        return r;
    }
};

}  // namespace gardner_test
