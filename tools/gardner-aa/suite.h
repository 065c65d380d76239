// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// A run of gardner-aa: the renders the options ask for, each setup
/// measured against its reference, the table, and the output folder.
/// Every function returns its failure; only main() exits.
///
///     Options o;  ... parse_args() ...
///     Results results;
///     if (Status s = run(o, progress, stdout, results); !s.ok())
///         tools::exit_with_error(s);  // exits s.exit_status()

#include "measure.h"
#include "options.h"
#include "report.h"
#include "shaders.h"

#include "common/program.h"

#include <OpenImageIO/texture.h>

#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace gardner::aa {

/// Reports what a run is doing ("sky: reference 16x16"), one line each.
using ProgressFn = std::function<void(const std::string&)>;

/// One render the table compares.
struct Variant {
    std::string name;
    const Shader* shader = nullptr;
    int n                = 1;  ///< n × n stratified samples (1: the centre)
    bool planar_only     = false;  ///< not on the ellipsoids (TextureSystem)
};

/// Everything the scenes share: the textures, shaders and rows.
struct Setup {
    const Options* o = nullptr;
    Lighting light;
    Translucency tr;
    /// The model's texture in each mode of model.md §5.3: none,
    /// truncate, fade, box.
    std::vector<GardnerTexture> textures;
    /// The TextureSystem the ts rows look up (destroyed after them).
    std::unique_ptr<OIIO::TextureSystem, void (*)(OIIO::TextureSystem*)> ts {
        nullptr, [](OIIO::TextureSystem* t) { OIIO::TextureSystem::destroy(t); }
    };
    /// The textures of the r1 and r2 rows and the experiments.
    std::vector<std::unique_ptr<GardnerTexture>> revisions;
    std::vector<std::unique_ptr<Shader>> shaders;
    std::vector<Variant> variants;  ///< the table's rows after the reference
    const Shader* none = nullptr;   ///< aa=none, for the references
    std::string log;                ///< notes for the table's header

    /// The rows of setup `name` (no TextureSystem rows on the ellipsoids).
    std::vector<const Variant*> variants_of(const std::string& name) const;
};

/// Every render but the TextureSystem rows, with the options' model keys:
/// the four modes, revision 1's (unless --no-revision-1), revision 2's box
/// (unless --no-revision-2), the experiments box+erf and box+sb if asked
/// for, and 4×4 aa=none.  A usage failure (the keys) if a texture cannot
/// be made.
Status
make_setup(const Options& o, Setup& setup);

/// The camera of setup `name`'s `frame` of `nframes`, W × H pixels; the
/// failure ("setup 'sky': ...") if the setup cannot be made.
Expected<std::unique_ptr<View>>
make_view(const Setup& setup, const std::string& name, int frame, int W, int H,
          int nframes);

/// The rows ts trilinear and ts aniso: one period of the texture baked at
/// `path` (a .tx file) by maketx, looked up by TextureSystem; none (a note
/// in setup.log) when the texture does not repeat.  The failure if baking
/// fails.
Status
add_texture_system(Setup& setup, const std::string& path,
                   const ProgressFn& progress);

/// Images of one setup, frames stacked top to bottom.
struct SetupImages {
    int width = 0, height = 0;     ///< of the stack
    std::vector<float> reference;  ///< T, TR, S, nu, distance, measured
    std::vector<std::vector<float>> renders;  ///< per variant: T, TR, S
    std::vector<std::string> names;           ///< per variant: its row
};

/// What a run measured.
struct Results {
    std::vector<Row> rows;  ///< per setup: the reference, then each variant
    std::vector<std::pair<std::string, Bins>> bins;
    std::vector<std::pair<std::string, SetupImages>> images;
    std::string table;  ///< format_table() under the header
};

/// The table's rows of one setup, its bins and images, appended to
/// `results`.  The failure if a view or the FFT fails.
Status
measure_setup(const Setup& setup, const std::string& name,
              const ProgressFn& progress, Results& results);

/// The table's header: the command line, the model, the setups' sizes and
/// cameras, and setup.log.
std::string
format_header(const Setup& setup);

/// table.txt, table.csv, profile.csv and every setup's images, staged in
/// `out` (OutputDir::commit() moves them into place).
Status
write_outputs(const Results& results, OutputDir& out);

/// The options sweep sky `k` is measured with (setups.h, sweep_sky()):
/// `o` with the sky's seed, heading, roll and pitch.
Options
sweep_options(const Options& o, int k);

/// The scene text (gardner-composite's JSON) of setup `name` (sky,
/// sky_rotated, ellipsoids or a sweep sky), frame 0 at o.width × o.height
/// with the model keys: what the setup renders through the scene library.
std::string
setup_scene_text(const Options& o, const std::string& name);

/// The whole run: make the renders, check every camera, open --out (before
/// anything is measured), bake for TextureSystem, measure every setup,
/// print the table on `table_stream` (if not null) and write the outputs.
/// A failure is the tools' Status (common/program.h): status 2 where the
/// command line asked for something that cannot be, 1 where the run failed.
/// Rows run on at most o.threads threads of OpenImageIO's pool (0: all of
/// it; main() sizes it with the `threads` attribute), with the same
/// results on any number.  The failure if anything fails; the output
/// folder is then as it was.
Status
run(const Options& o, const ProgressFn& progress, std::FILE* table_stream,
    Results& results);

}  // namespace gardner::aa
