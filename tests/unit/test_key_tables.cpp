// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// The documents' key tables agree with the key table (keys.h): each row's
/// keys are keys of the table's section, its default is the table's, its
/// range is written with the table's bounds and brackets, and an enum's
/// words are all listed; and every key of the plug-in, the model, the
/// scene's camera and sun is documented.

#include "gardner/keys.h"

#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace gardner;

namespace {

/// The repository's root, from this file's path (tests/unit/...).
std::string
source_root()
{
    std::string f = __FILE__;
    return f.substr(0, f.rfind("/tests/unit/"));
}

std::vector<std::string>
split(const std::string& s, const std::string& sep)
{
    std::vector<std::string> parts;
    size_t start = 0;
    while (true) {
        size_t at = s.find(sep, start);
        parts.push_back(s.substr(start, at - start));
        if (at == std::string::npos)
            return parts;
        start = at + sep.size();
    }
}

std::string
strip(std::string s)
{
    while (!s.empty() && (s.front() == ' ' || s.front() == '`'))
        s.erase(0, 1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '`'))
        s.pop_back();
    return s;
}

/// Without backticks and spaces, with ≥ and ≤ as >= and <=.
std::string
normal(std::string s)
{
    for (auto [from, to] :
         { std::pair<std::string, std::string> { "≥", ">=" }, { "≤", "<=" } })
        for (size_t at; (at = s.find(from)) != std::string::npos;)
            s.replace(at, from.size(), to);
    std::string out;
    for (char c : s)
        if (c != '`' && c != ' ')
            out += c;
    return out;
}

/// One row of a documented key table.
struct DocRow {
    std::string file, heading, line;
    std::vector<std::string> names;  ///< the backticked names of cell 1
    std::string defaults;            ///< the `default` cell
    std::string accepted;            ///< `accepted`, else `meaning`
};

/// The tables of `file` whose first header cell is `key` or `name`, under
/// the headings `headings` maps to a section.
std::vector<std::pair<std::string, DocRow>>
doc_rows(const std::string& file,
         const std::vector<std::pair<std::string, std::string>>& headings)
{
    std::ifstream in(source_root() + "/" + file);
    REQUIRE(in);
    std::vector<std::pair<std::string, DocRow>> rows;
    std::string line, heading, section;
    std::vector<std::string> header;
    while (std::getline(in, line)) {
        if (line.rfind("#", 0) == 0) {
            heading = line;
            section.clear();
            for (auto& [h, s] : headings)
                if (line.find(h) != std::string::npos)
                    section = s;
            header.clear();
            continue;
        }
        if (line.rfind("|", 0) != 0) {
            header.clear();
            continue;
        }
        std::vector<std::string> cells = split(line.substr(1), " | ");
        for (std::string& c : cells)
            c = strip(c.back() == '|' ? c.substr(0, c.size() - 1) : c);
        if (header.empty()) {
            header = cells;
            continue;
        }
        if (cells[0].rfind("---", 0) == 0 || section.empty()
            || (header[0] != "key" && header[0] != "name"))
            continue;
        DocRow row { file, heading, line, {}, {}, {} };
        std::string first = "`" + cells[0] + "`";
        for (size_t at = 0; (at = first.find('`', at)) != std::string::npos;) {
            size_t end = first.find('`', at + 1);
            if (end == std::string::npos)
                break;
            std::string n = first.substr(at + 1, end - at - 1);
            if (!n.empty() && n.find(' ') == std::string::npos
                && n.find(',') == std::string::npos)
                row.names.push_back(n);
            at = end + 1;
        }
        for (size_t i = 0; i < header.size() && i < cells.size(); ++i) {
            if (header[i] == "default")
                row.defaults = cells[i];
            if (header[i] == "accepted"
                || (header[i] == "meaning" && row.accepted.empty()))
                row.accepted = cells[i];
        }
        rows.emplace_back(section, row);
    }
    return rows;
}

/// The default cell's part for the `i`-th of `n` keys: "0, 15, 0" or
/// "0; 0,0,0; 0" list one per key, "azimuth 0, elevation 45" names them.
std::string
default_part(const DocRow& row, size_t i)
{
    size_t n = row.names.size();
    for (const char* sep : { ";", ", " }) {
        std::vector<std::string> parts = split(row.defaults, sep);
        if (n > 1 && parts.size() == n) {
            std::string p = strip(parts[i]);
            if (p.rfind(row.names[i] + " ", 0) == 0)
                p = p.substr(row.names[i].size() + 1);
            return p;
        }
    }
    return row.defaults;
}

void
check_rows(const std::vector<std::pair<std::string, DocRow>>& rows,
           std::map<std::string, std::set<std::string>>& documented)
{
    for (const auto& [section, row] : rows) {
        for (size_t i = 0; i < row.names.size(); ++i) {
            const std::string& name = row.names[i];
            INFO(row.file << ": " << row.heading << "\n"
                          << row.line << "\n"
                          << section << "." << name);
            const KeyDesc* k = find_key(section, name);
            REQUIRE(k);
            documented[section].insert(name);
            std::string def = k->default_value;
            if (!def.empty() && !row.defaults.empty())
                CHECK(normal(default_part(row, i)).rfind(normal(def), 0) == 0);
            std::string range = k->range_text();
            if (!range.empty())
                CHECK(normal(row.accepted).find(normal(range))
                      != std::string::npos);
            if (k->type == KeyType::Enum && k->choices)
                for (const std::string& word : split(k->choices, ", "))
                    CHECK(("`" + row.accepted + "`").find("`" + word + "`")
                          != std::string::npos);
        }
    }
}

}  // namespace

TEST_CASE("Key tables: the documents' key tables agree with the key table",
          "[keys][docs]")
{
    std::map<std::string, std::set<std::string>> documented;
    check_rows(doc_rows("docs/plugin.md", { { "## Keys", "view" } }),
               documented);
    check_rows(doc_rows("docs/model.md",
                        { { "## 3. The texture", "model" },
                          { "## 5. Antialiasing", "model" },
                          { "## 6. Shading", "model" },
                          { "## 7. Translucency", "model" },
                          { "### 10.6 The plug-in's views", "view" } }),
               documented);
    check_rows(doc_rows("docs/compositor.md", { { "### `camera`", "camera" },
                                                { "### `sun`", "sun" } }),
               documented);
    // README.md points into docs/ and has no key table of its own.
    for (const char* section : { "view", "model", "camera", "sun" }) {
        INFO(section);
        for (const std::string& name : key_names(section)) {
            INFO(name);
            CHECK(documented[section].count(name) == 1);
        }
    }
}
