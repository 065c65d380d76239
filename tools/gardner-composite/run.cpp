// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "run.h"

#include "frame.h"
#include "gardner/scene/sequence.h"

#include "common/progress.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>
#include <unistd.h>

namespace gardner::composite {

using tools::Progress;
using tools::ProgressMode;
using tools::resolve_progress_mode;

namespace {

    /// The scene text, read and parsed once: each frame reads its scene from
    /// the document.  `seconds`: the time the parse took.
    Status read_document(const Options& o, SceneDocument& document,
                         std::string& base_dir, double& seconds)
    {
        std::string text;
        if (o.default_scene) {
            text = default_scene_text();
        } else {
            Status s = read_scene_file(o.scene_file, text, base_dir);
            if (!s.ok())
                return s.prefixed(o.scene_file + ": ");
        }
        auto t0  = std::chrono::steady_clock::now();
        Status s = document.parse(text);
        if (!s.ok())
            return s.prefixed(scene_name(o) + ": ");
        seconds = std::chrono::duration<double>(std::chrono::steady_clock::now()
                                                - t0)
                      .count();
        return {};
    }

    /// The -o names of frame `f`.
    std::vector<std::string> frame_paths(const Options& o, int f)
    {
        std::vector<std::string> paths;
        for (const std::string& p : o.outputs)
            paths.push_back(frame_file_name(p, f, o.frame_padding));
        return paths;
    }

    /// A sequence's outputs, before the first frame is rendered: every
    /// output's folder and name at the first and the last frame (whose number
    /// is the longest), and at every frame where the folder holds the number.
    Status check_sequence_outputs(const Options& o)
    {
        auto folder = [](const std::string& p) {
            return p.substr(0, p.find_last_of('/') + 1);
        };
        const int first = *std::min_element(o.frames.begin(), o.frames.end());
        const int last  = *std::max_element(o.frames.begin(), o.frames.end());
        for (size_t k = 0; k < o.outputs.size(); ++k) {
            bool per_frame = folder(frame_paths(o, first)[k])
                             != folder(frame_paths(o, last)[k]);
            std::set<std::string> folders;
            for (int f :
                 per_frame ? o.frames : std::vector<int> { first, last }) {
                std::string path = frame_paths(o, f)[k];
                if (per_frame && !folders.insert(folder(path)).second)
                    continue;
                OutputFile plan;
                if (Status why = plan_output(path, plan); !why.ok())
                    return why.prefixed("-o " + path + ": ");
            }
        }
        return {};
    }

    /// A sequence's scene at every frame where a keyframed value changes, and
    /// at the first and last of the rest (animation.h), so that a value that
    /// goes wrong late in the range stops the run before any file is written.
    /// A long check shows its progress.
    Status check_sequence_scenes(const Options& o,
                                 const SceneDocument& document,
                                 const std::string& base_dir)
    {
        std::vector<int> check = document.frames_to_check(o.frames, o.fps);
        ProgressMode mode      = resolve_progress_mode(o.progress, o.quiet,
                                                       o.verbose,
                                                       isatty(fileno(stderr)));
        Progress progress(stderr,
                          check.size() >= 2000 ? mode : ProgressMode::None,
                          "gardner-composite: checking: ");
        if (progress.active())
            std::fprintf(stderr,
                         "gardner-composite: checking the scene at %zu "
                         "frame(s)\n",
                         check.size());
        for (size_t k = 0; k < check.size(); ++k) {
            Scene scene;
            if (Status e = load_frame_scene(o, document, base_dir,
                                            check[k] / o.fps, check[k], scene);
                !e.ok()) {
                progress.finish();
                return e;
            }
            if (k % 500 == 0)
                progress.update(int(k), int(check.size()));
        }
        progress.update(int(check.size()), int(check.size()));
        progress.finish();
        return {};
    }

}  // namespace

Status
run(const Options& o)
{
    SceneDocument document;
    std::string base_dir;
    double parse_seconds = 0;
    if (Status e = read_document(o, document, base_dir, parse_seconds); !e.ok())
        return e;
    if (o.frames.empty())
        return render_frame(o, document, base_dir,
                            { o.time, -1, o.outputs, parse_seconds });
    if (Status e = check_sequence_outputs(o); !e.ok())
        return e;
    if (Status e = check_sequence_scenes(o, document, base_dir); !e.ok())
        return e;
    for (int f : o.frames) {
        // The parse is counted in the first frame's setup time.
        if (Status e
            = render_frame(o, document, base_dir,
                           { f / o.fps, f, frame_paths(o, f), parse_seconds });
            !e.ok())
            return e;
        parse_seconds = 0;
    }
    return {};
}

}  // namespace gardner::composite
