// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// gardner-keys-doc: docs/keys.md, every key of the key table (keys.h) with
// its type, default, range and where it is read, written to stdout:
//
//     build/tests/keys_doc/gardner-keys-doc > docs/keys.md
//
// Every reader's table is registered first (the model's, the plug-in's
// view keys, the scene's, gardner-aa's), then key_table() and the KeyDesc
// fields are read; a section this file does not know is listed under its
// own name.

#include "gardner/keys.h"
#include "gardner/presets.h"
#include "gardner/scene/scene.h"

#include "gardner_name.h"
#include "setups.h"

#include <cstdio>
#include <string>
#include <vector>

namespace {

using gardner::KeyDesc;
using gardner::KeyType;

/// Where the keys of `section` are read, as the documents name the places.
std::string
where(const std::string& section)
{
    if (section == "model")
        return "the plug-in's names (`gardner:`, the REST form and preset "
               "files, [plugin.md](plugin.md)), a scene's layers "
               "([compositor.md](compositor.md)) and gardner-aa's "
               "`key=value` arguments ([aa.md](aa.md))";
    if (section == "view")
        return "the plug-in's names (`gardner:`, the REST form and preset "
               "files, [plugin.md](plugin.md))";
    if (section == "aa")
        return "gardner-aa's `key=value` arguments ([aa.md](aa.md)); its "
               "sky's other keys are the plug-in's";
    if (section == "layer")
        return "a scene file: each object of `layers` "
               "([compositor.md](compositor.md))";
    if (section == "cluster" || section == "field" || section == "ground")
        return "a scene file: a layer of `\"type\": \"" + section
               + "\"` ([compositor.md](compositor.md))";
    return "a scene file: `" + section + "` ([compositor.md](compositor.md))";
}

/// True for the sections read from text (names, preset files, command
/// lines); the others are read from a scene's JSON.
bool
read_from_text(const std::string& section)
{
    return section == "model" || section == "view" || section == "aa";
}

/// What a value may be, as it is written where the key is read: the text
/// the messages give, or for a scene's arrays and booleans their JSON form.
std::string
accepted_text(const KeyDesc& k)
{
    // The one word list the table leaves to its owner: `preset`'s, the
    // cloud types of presets.h.
    if (k.type == KeyType::Enum && !k.choices)
        return "one of none, " + gardner::cloud_preset_names();
    if (read_from_text(k.section))
        return k.expected_text();
    std::string each = k.range.bounded_below() || k.range.bounded_above()
                           ? ", each " + k.range.text()
                           : "";
    switch (k.type) {
    case KeyType::Vec3: return "three numbers [x, y, z]" + each;
    case KeyType::Bool: return "true or false";
    case KeyType::Size:
        return "an array [width, height] of integers in " + k.range_text();
    default: return k.expected_text();
    }
}

std::string
type_text(const KeyDesc& k)
{
    switch (k.type) {
    case KeyType::Int: return "integer";
    case KeyType::Real: return "number";
    case KeyType::Enum: return "word";
    case KeyType::Vec3: return "3 numbers";
    case KeyType::Bool: return "boolean";
    case KeyType::String: return "string";
    case KeyType::Size: return "size";
    case KeyType::List: return "list";
    }
    return "";
}

/// `text` as one cell of a Markdown table.
std::string
cell(const std::string& text)
{
    std::string out;
    for (char c : text) {
        if (c == '|')
            out += "\\|";
        else if (c == '\n')
            out += ' ';
        else
            out += c;
    }
    return out.empty() ? "—" : out;
}

/// The sections in the table's order.
std::vector<std::string>
sections()
{
    std::vector<std::string> out;
    for (const KeyDesc& k : gardner::key_table())
        if (out.empty() || out.back() != k.section)
            out.emplace_back(k.section);
    return out;
}

void
print_section(const std::string& section)
{
    std::printf("\n## `%s`\n\nRead from %s.\n\n", section.c_str(),
                where(section).c_str());
    std::printf("| key | type | default | range | accepted | meaning |\n");
    std::printf("|---|---|---|---|---|---|\n");
    for (const KeyDesc& k : gardner::key_table()) {
        if (section != k.section)
            continue;
        std::string range = k.type == KeyType::Enum
                                ? std::string(k.choices ? k.choices : "")
                                : k.range_text();
        std::printf("| `%s` | %s | %s | %s | %s | %s |\n", k.name,
                    type_text(k).c_str(), cell(k.default_value).c_str(),
                    cell(range).c_str(), cell(accepted_text(k)).c_str(),
                    cell(k.description).c_str());
    }
}

}  // namespace

int
main()
{
    // Each reader registers its table when first asked for it, in the
    // order the page lists them.
    gardner::model_key_table();
    gardner::view_key_table();
    gardner::scene::scene_key_table();
    gardner::aa::aa_key_table();
    std::printf(
        "<!-- Generated by tests/keys_doc (gardner-keys-doc) from the key "
        "table,\n     lib/gardner/keys.h; do not edit: run\n"
        "     build/tests/keys_doc/gardner-keys-doc > docs/keys.md -->\n\n"
        "# Every key\n\n"
        "Every key the project reads, from the one table its readers "
        "validate\nwith (`lib/gardner/keys.h`): its type, default, range, "
        "what a value\nmay be and where it is read.  A value outside the "
        "range is refused\nwith a message that names the key (`key "
        "'pitch'`) or, in a scene, its\nJSON path (`camera.pitch`), and "
        "says what is accepted.  In a scene a\nmodel key of three numbers "
        "is an array too (`\"color\": [1, 1, 1]`).\nWhat the keys do is "
        "in the documents each section names.\n");
    for (const std::string& s : sections())
        print_section(s);
    return 0;
}
