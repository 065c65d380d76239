// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// One frame of gardner-composite, from the scene document to its files:
/// planned (the scene at the frame's time, the region, the outputs, the
/// memory the render needs) before any pixel is rendered or any file
/// touched, then rendered and written.  Every function returns what went
/// wrong, with the exit status it calls for; only main() prints and exits.

#include "command_line.h"
#include "gardner/scene/render.h"
#include "gardner/scene/scene.h"
#include "output.h"

#include <cstdint>
#include <string>
#include <vector>

namespace gardner::composite {

using namespace gardner::scene;  // the scene library, which the tool fronts


/// One frame to render.
struct FrameJob {
    double time = 0;   ///< seconds: the keyframes' time
    int frame   = -1;  ///< the frame number; -1 outside a sequence
    std::vector<std::string> paths;  ///< the -o names, frame number in
    /// Seconds spent before this frame (parsing the scene text once for
    /// every frame), added to the setup time that -v reports.
    double setup_seconds = 0;
};

/// One frame, planned: everything that can still be wrong is checked
/// before any pixel is rendered or any file touched.
struct FramePlan {
    Scene scene;
    PixelRect region;
    std::vector<OutputFile> files;
    bool want_exr = false, want_display = false;
    uint64_t need = 0, limit = 0;  ///< bytes: estimated, allowed
};

/// The memory a render of `scene` needs, in bytes: the large buffers only
/// (the EXR's pixels, `half` or float, the display image, a background
/// plate and, while it is read, its source).
uint64_t
estimate_memory(const Scene& scene, const PixelRect& region,
                const std::vector<OutputFile>& files, bool half);

/// The default of --max-memory: half of the physical memory.
uint64_t
default_memory_limit();

/// The scene as messages name it: the file, or "default scene".
std::string
scene_name(const Options& options);

/// The scene of `document` at `time`, with --res applied; the error names
/// the scene (and the frame, `frame` >= 0).
Status
load_frame_scene(const Options& options, const SceneDocument& document,
                 const std::string& base_dir, double time, int frame,
                 Scene& scene);

/// The pixels to render: --region, tile I of --tile's grid, or the whole
/// W×H frame; a bad --region or --tile is a usage error.
Status
frame_region(const Options& options, int W, int H, PixelRect& part);

/// Plan `job` into `plan` (reset first): the scene, the region, each
/// output checked (plan_output(), which probes its folder) and the memory
/// estimate against --max-memory.
Status
plan_frame(const Options& options, const SceneDocument& document,
           const std::string& base_dir, const FrameJob& job, FramePlan& plan);

/// Plan, render and write `job`: every output to its temporary, then all
/// renamed into place (output.h), or none.  -v (or a terminal) gets a
/// summary line with the times.
Status
render_frame(const Options& options, const SceneDocument& document,
             const std::string& base_dir, const FrameJob& job);

}  // namespace gardner::composite
