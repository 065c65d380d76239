// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The text form of a parameter list, `key=value:key=value`, shared by the
/// plug-in's `gardner:` names and every later reader of parameter text.
/// Pairs are separated by `:` (as oiiotool separates its modifiers); `,`
/// separates the components of a vector value; a `,` that is followed by
/// `name=` also starts a new pair, so `res=512x256,seed=3` is two pairs and
/// `window=0,0,2,1` is one.

#include "gardner/status.h"

#include <string>
#include <string_view>
#include <vector>

namespace gardner {

struct KeyValue {
    std::string key;
    std::string value;
};

/// Split `text` into pairs, or say what is wrong ("'seed3' is not of the
/// form key=value").  Empty pairs
/// (`a=1::b=2`) are skipped; keys are not checked here.
Status
split_key_values(std::string_view text, std::vector<KeyValue>& out);

/// One pair's text, `key=value` (blanks around either trimmed), appended to
/// `out`; an empty or blank `piece` is skipped; or what is wrong.  For
/// readers with other separators
/// (the REST form's `&`).
Status
append_key_value(std::string_view piece, std::vector<KeyValue>& out);

}  // namespace gardner
