// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/scene/sequence.h"

#include <OpenImageIO/filesystem.h>

#include <climits>
#include <cstdint>
#include <cstdlib>

namespace gardner::scene {

namespace {

    /// One integer of a frame list at `text[k]`, with an optional leading
    /// minus, |value| <= 99999999; advances `k`.
    bool scan_int(const std::string& text, size_t& k, int64_t& value)
    {
        size_t start = k;
        if (k < text.size() && text[k] == '-')
            ++k;
        size_t digits = k;
        while (k < text.size() && text[k] >= '0' && text[k] <= '9'
               && k - digits < 9)
            ++k;
        if (k == digits
            || (k < text.size() && text[k] >= '0' && text[k] <= '9'))
            return false;
        value = std::stoll(text.substr(start, k - start));
        return std::llabs(value) <= 99999999;
    }

}  // namespace

Status
parse_frames(const std::string& text, std::vector<int>& frames)
{
    frames.clear();
    const std::string expected
        = "expected frames as oiiotool's --frames gives them: N, A-B, A-BxS "
          "or A-ByS (S a whole number, not 0), comma-separated, frames "
          "in -99999999..99999999";
    // OpenImageIO's enumerate_sequence() is oiiotool's own reading of the
    // list, but it accepts what it cannot read ("1.5" is 1, "abc" yields
    // a frame) and would build a list of any length: the syntax is checked
    // and the frames counted here first, then the list is its.
    int64_t count = 0;
    size_t start  = 0;
    while (true) {
        size_t comma     = text.find(',', start);
        std::string part = text.substr(start, comma == std::string::npos
                                                  ? std::string::npos
                                                  : comma - start);
        size_t k         = 0;
        int64_t a = 0, b = 0, step = 1;
        char kind = 'x';
        bool ok   = scan_int(part, k, a);
        b         = a;
        if (ok && k < part.size()) {
            ok = part[k] == '-' && scan_int(part, ++k, b);
            if (ok && k < part.size()) {
                kind = part[k];
                ok   = (kind == 'x' || kind == 'y') && scan_int(part, ++k, step)
                     && k == part.size() && step != 0;
            }
        }
        if (!ok)
            return Status::error("'" + part + "' in '" + text
                                 + "': " + expected);
        const int64_t span = std::llabs(b - a), s = std::llabs(step);
        const int64_t stepped = span / s + 1;
        count += kind == 'x' ? stepped : span + 1 - stepped;
        if (count > 1000000)
            return Status::error("'" + text + "': more than a million frames");
        if (comma == std::string::npos)
            break;
        start = comma + 1;
    }
    if (count == 0)
        return Status::error("'" + text
                             + "': no frames (a y step of 1 leaves none)");
    if (!OIIO::Filesystem::enumerate_sequence(text, frames)
        || int64_t(frames.size()) != count) {
        frames.clear();
        return Status::error("'" + text + "': " + expected);
    }
    return {};
}

std::string
frame_pattern_warning(const std::string& name, int padding)
{
    if (padding > 0 || name.find("##") == std::string::npos)
        return {};
    size_t k = name.find("##"), n = 0;
    while (k + n < name.size() && name[k + n] == '#')
        ++n;
    return "-o " + name + ": '" + std::string(n, '#') + "' is "
           + std::to_string(4 * n)
           + " digits in oiiotool's convention (4 per #), which this "
             "follows, not "
           + std::to_string(n) + " as in Nuke's; for " + std::to_string(n)
           + " digits write '" + std::string(n, '@')
           + "' or give --framepadding " + std::to_string(n);
}

bool
has_frame_pattern(const std::string& name)
{
    std::string normalized, framespec;
    return OIIO::Filesystem::parse_pattern(name.c_str(), 0, normalized,
                                           framespec);
}

std::string
frame_file_name(const std::string& name, int frame, int padding)
{
    // OpenImageIO's own pattern functions, the ones oiiotool uses.
    std::string normalized, framespec;
    std::vector<std::string> names;
    if (!OIIO::Filesystem::parse_pattern(name.c_str(), padding, normalized,
                                         framespec)
        || !OIIO::Filesystem::enumerate_file_sequence(normalized, { frame },
                                                      names)
        || names.size() != 1)
        return name;
    return names[0];
}

}  // namespace gardner::scene