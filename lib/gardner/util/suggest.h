// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// "Did you mean": the accepted name closest to a misspelt one, for every
/// reader's unknown-key message (the plug-in's names, the model keys, the
/// scene file, gardner-aa), so that `centre` is answered with `center`
/// rather than with a list to search.

#include <algorithm>
#include <cctype>
#include <string>
#include <string_view>
#include <vector>

namespace gardner {

/// The edit distance of `a` and `b` ignoring case: insertions, deletions,
/// substitutions and transpositions of two neighbouring letters each count
/// 1 (the optimal string alignment distance), so `centre` is 1 from
/// `center` and `sede` 1 from `seed`.
inline size_t
edit_distance(std::string_view a, std::string_view b)
{
    auto same = [](char x, char y) {
        return std::tolower(static_cast<unsigned char>(x))
               == std::tolower(static_cast<unsigned char>(y));
    };
    const size_t n = a.size(), m = b.size();
    // Three rows of the table: i - 2, i - 1 and i.
    std::vector<size_t> before(m + 1), prev(m + 1), row(m + 1);
    for (size_t j = 0; j <= m; ++j)
        prev[j] = j;
    for (size_t i = 1; i <= n; ++i) {
        row[0] = i;
        for (size_t j = 1; j <= m; ++j) {
            size_t cost = same(a[i - 1], b[j - 1]) ? 0 : 1;
            row[j]      = std::min(
                     { prev[j] + 1, row[j - 1] + 1, prev[j - 1] + cost });
            if (i > 1 && j > 1 && same(a[i - 1], b[j - 2])
                && same(a[i - 2], b[j - 1]))
                row[j] = std::min(row[j], before[j - 2] + 1);
        }
        std::swap(before, prev);
        std::swap(prev, row);
    }
    return prev[m];
}

/// The largest edit distance at which a word of `length` characters is
/// taken for a misspelling: 1 up to 4 characters, 2 up to 8, then 3 — and
/// always less than the length, so that a one-letter word suggests
/// nothing.
inline size_t
suggestion_distance(size_t length)
{
    size_t d = length <= 4 ? 1 : length <= 8 ? 2 : 3;
    return std::min(d, length ? length - 1 : 0);
}

/// The name of `names` closest to `word` by edit_distance(), within
/// suggestion_distance() of the word's length; the first of equally close
/// names; empty when none is that close (or `word` is itself a name).
inline std::string
closest_name(std::string_view word, const std::vector<std::string>& names)
{
    const size_t limit = suggestion_distance(word.size());
    std::string best;
    size_t best_d = limit + 1;
    for (const std::string& name : names) {
        if (name == word)
            return {};
        size_t d = edit_distance(word, name);
        if (d < best_d) {
            best_d = d;
            best   = name;
        }
    }
    return best;
}

/// The one form of every reader's message for a key it does not know:
/// "unknown key 'KEY'CONTEXT; did you mean 'NAME'? Expected one of
/// ACCEPTED", or without a close name "unknown key 'KEY'CONTEXT; expected
/// one of ACCEPTED".  `names` are the keys to suggest from; `accepted`
/// says what is accepted in the reader's words ("center, radii, or a model
/// key (...)"); `context` follows the key (" (in 'sede=3')"), or is empty.
inline std::string
unknown_key_text(std::string_view key, std::string_view context,
                 const std::vector<std::string>& names,
                 std::string_view accepted)
{
    std::string m = "unknown key '" + std::string(key) + "'"
                    + std::string(context);
    std::string near = closest_name(key, names);
    if (!near.empty())
        return m + "; did you mean '" + near + "'? Expected one of "
               + std::string(accepted);
    return m + "; expected one of " + std::string(accepted);
}

}  // namespace gardner
