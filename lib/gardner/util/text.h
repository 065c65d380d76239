// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// Text helpers shared by every reader and printer of parameter text:
/// numbers print in the shortest form that reads back to the same double.

#include <glm/vec3.hpp>

#include <cctype>
#include <charconv>
#include <string>
#include <string_view>

namespace gardner {

/// `s` without leading and trailing white space.
inline std::string_view
trim(std::string_view s)
{
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front())))
        s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())))
        s.remove_suffix(1);
    return s;
}

/// The shortest text that parse_number() reads back to exactly `v`.
inline std::string
format_number(double v)
{
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof(buf), v);
    return std::string(buf, r.ptr);
}

/// "x,y,z", as vector values are written.
inline std::string
format_vec3(const glm::dvec3& v)
{
    return format_number(v.x) + "," + format_number(v.y) + ","
           + format_number(v.z);
}

}  // namespace gardner
