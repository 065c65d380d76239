// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// What gardner-aa writes: the table (text and CSV), the error profile
/// for the plot, and images, all staged in a hidden folder inside the
/// output folder and renamed into place only once every file is complete,
/// so a run that fails leaves no partial outputs.

#include "measure.h"

#include <memory>
#include <string>
#include <vector>

namespace gardner::aa {

/// One line of the table: one render of one setup.
struct Row {
    std::string setup;
    std::string mode;    ///< none, truncate, fade, box, box r1, ..., reference
    int spp        = 1;  ///< samples per pixel
    bool reference = false;
    Stats stats;
    double ns_per_pixel = 0;
};

/// The fixed-width text table, then the targets checked per setup
/// and channel.
std::string
format_table(const std::vector<Row>& rows, const std::string& header);

/// Every measured figure, one line per (setup, mode, channel).
std::string
format_csv(const std::vector<Row>& rows);

/// RMSE per bin of distance (sky, ellipsoids) or ν (zoom), for the plot.
std::string
format_profile(const std::vector<Row>& rows,
               const std::vector<std::pair<std::string, Bins>>& bins);

/// The row the targets judge: the model's default mode.
constexpr const char* kDefaultRow = "box";

/// Issue 22's targets for kDefaultRow, by the kind of setup.
enum class TargetKind {
    Sky,        ///< sky, sky_rotated and the sweep skies
    Zoom,       ///< the plane view's zoom sweep
    Ellipsoids  ///< the ellipsoid field
};

/// The kind of setup `setup` (table.csv's setup column).
TargetKind
target_kind(const std::string& setup);

/// A target on the RMSE: at most `limit` times the RMSE of row `against`.
struct Target {
    std::string against;
    double limit = 0;
};

/// The RMSE target of `kind` on `channel` (T, TR, S): over ts aniso's
/// 0.5, 0.9, 0.9 on the skies and 0.6 on the zoom; over the 4x4 render's
/// 1.0, 1.5, 1.5 on the ellipsoids.
Target
rmse_target(TargetKind kind, int channel);

/// On every animated setup: flicker at most this times the 4x4 render's.
constexpr double kFlickerTarget = 0.8;
/// On every setup: time per pixel at most this times the 4x4 render's.
constexpr double kTimeTarget = 0.125;

/// table.txt's last section: each target per setup and channel with its
/// figure and `met` or `MISSED`, then the counts.
std::string
format_targets(const std::vector<Row>& rows);

/// `mode`'s figure over `against`'s, of one setup and channel (NaN when a
/// row is missing).
double
ratio_of(const std::vector<Row>& rows, const std::string& name, int channel,
         const std::string& mode, const std::string& against,
         double (ChannelStats::*figure)() const);

/// A staging folder inside `dir`; files are written there and moved into
/// `dir` by commit().  Destruction removes the staging folder and anything
/// not committed.
class OutputDir {
public:
    /// The folder `dir` (created if missing) and its staging folder; a
    /// usage failure (option '--out') if either cannot be made.
    static Expected<std::unique_ptr<OutputDir>> open(const std::string& dir);
    ~OutputDir();

    /// A path in the staging folder for a scratch file never committed.
    std::string scratch(const std::string& name) const;

    Status write_text(const std::string& name, const std::string& text);
    /// A float OpenEXR of `nch` interleaved channels, row 0 at the top.
    Status write_image(const std::string& name,
                       const std::vector<std::string>& channels, int width,
                       int height, const std::vector<float>& pixels);
    /// Move every written file into the folder; the failure if a rename
    /// fails.
    Status commit();

private:
    std::string m_dir, m_stage;
    std::vector<std::string> m_files;
};

}  // namespace gardner::aa
