// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/key_values.h"

#include "gardner/util/text.h"

#include <cctype>

namespace gardner {

namespace {

    bool is_key_char(char c)
    {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    }

    /// True when `s` starts with `name=`, name being [A-Za-z_][A-Za-z0-9_]*.
    bool starts_with_key(std::string_view s)
    {
        if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0])))
            return false;
        size_t i = 0;
        while (i < s.size() && is_key_char(s[i]))
            ++i;
        return i > 0 && i < s.size() && s[i] == '=';
    }

}  // namespace



Status
split_key_values(std::string_view text, std::vector<KeyValue>& out)
{
    std::vector<std::string_view> pairs;
    size_t start = 0;
    for (size_t i = 0; i <= text.size(); ++i) {
        bool end = i == text.size() || text[i] == ':'
                   || (text[i] == ',' && starts_with_key(text.substr(i + 1)));
        if (end) {
            pairs.push_back(text.substr(start, i - start));
            start = i + 1;
        }
    }
    for (std::string_view p : pairs)
        if (Status s = append_key_value(p, out); !s.ok())
            return s;
    return {};
}



Status
append_key_value(std::string_view piece, std::vector<KeyValue>& out)
{
    piece = trim(piece);
    if (piece.empty())
        return {};
    size_t eq = piece.find('=');
    if (eq == std::string_view::npos || eq == 0)
        return Status::error("'" + std::string(piece)
                             + "' is not of the form key=value");
    out.push_back({ std::string(trim(piece.substr(0, eq))),
                    std::string(trim(piece.substr(eq + 1))) });
    return {};
}

}  // namespace gardner
