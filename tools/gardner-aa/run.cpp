// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// The whole run (suite.h, run()): a Setup for the suite's setups and one
/// per sweep sky, their bakes, the measurements, the table and the
/// outputs.

#include "suite.h"

#include "cleanup.h"
#include "setups.h"

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <unistd.h>
#include <vector>

namespace gardner::aa {

namespace {

    /// A folder for the baked textures, removed when done (and, through
    /// cleanup.h, when the program ends early).
    struct ScratchDir {
        std::string path;
        std::vector<std::string> files;
        ScratchDir()
        {
            const char* tmp = std::getenv("TMPDIR");
            std::string t   = std::string(tmp && *tmp ? tmp : "/tmp")
                            + "/gardner-aa.XXXXXX";
            std::vector<char> buf(t.begin(), t.end());
            buf.push_back('\0');
            if (mkdtemp(buf.data())) {
                path = buf.data();
                cleanup_register(path);
            }
        }
        /// The path of texture file `stem`.tx in the folder, removed with
        /// it; make_texture writes `stem`.temp.tx, then renames it.
        std::string texture(const std::string& stem)
        {
            if (path.empty())
                return "";
            for (const char* ext : { ".temp.tx", ".tx" }) {
                files.push_back(path + "/" + stem + ext);
                cleanup_register(files.back());
            }
            return files.back();
        }
        ~ScratchDir()
        {
            for (const std::string& f : files)
                std::remove(f.c_str());
            if (!path.empty())
                rmdir(path.c_str());
        }
    };

    /// The setups a run measures: the suite's, with the options' keys,
    /// and each sweep sky's, with its own seed and camera (sweep_options()).
    struct RunSetups {
        Setup main;
        struct Sweep {
            Options o;
            Setup setup;
        };
        std::vector<std::unique_ptr<Sweep>> sweeps;

        /// The Setup that measures setup `name`.
        const Setup& of(const std::string& name) const
        {
            for (const auto& s : sweeps)
                if (s->o.setups.front() == name)
                    return s->setup;
            return main;
        }
    };

    /// Every setup's renders and camera, before anything is written.
    Status make_setups(const Options& o, RunSetups& setups)
    {
        if (Status s = make_setup(o, setups.main); !s.ok())
            return s;
        for (const std::string& name : o.setups)
            if (int k = sweep_index(name)) {
                auto sw      = std::make_unique<RunSetups::Sweep>();
                sw->o        = sweep_options(o, k);
                sw->o.setups = { name };
                if (Status s = make_setup(sw->o, sw->setup); !s.ok())
                    return s;
                setups.sweeps.push_back(std::move(sw));
            }
        for (const std::string& name : o.setups) {
            const Setup& setup = setups.of(name);
            const bool zoom    = name == "zoom";
            const int W        = zoom ? setup.o->zoom_width : setup.o->width;
            const int H        = zoom ? setup.o->zoom_height : setup.o->height;
            if (auto view = make_view(setup, name, 0, W, H, o.zoom_frames);
                !view)
                return view.status();
        }
        return {};
    }

    /// What a user would do instead: bake one period, maketx,
    /// TextureSystem; for the suite's planar setups, and for each sweep
    /// sky its own seed's texture.
    Status add_texture_systems(const Options& o, RunSetups& setups,
                               ScratchDir& scratch, const ProgressFn& progress)
    {
        if (!o.texture_system)
            return {};
        bool planar = false;
        for (const std::string& s : o.setups)
            planar |= s != "ellipsoids" && !sweep_index(s);
        if (planar)
            if (Status s = add_texture_system(setups.main,
                                              scratch.texture("bake"),
                                              progress);
                !s.ok())
                return s;
        for (auto& sw : setups.sweeps) {
            const std::string& name = sw->o.setups.front();
            if (Status s = add_texture_system(sw->setup,
                                              scratch.texture("bake_" + name),
                                              progress);
                !s.ok())
                return s.prefixed("setup '" + name + "': ");
        }
        // The sweep's notes are the suite's but for the bake's time.
        if (setups.main.log.empty() && !setups.sweeps.empty())
            setups.main.log = setups.sweeps.front()->setup.log;
        return {};
    }

    /// TextureSystem's error, if any lookup failed.
    Status texture_system_errors(const RunSetups& setups)
    {
        std::vector<const Setup*> all { &setups.main };
        for (const auto& sw : setups.sweeps)
            all.push_back(&sw->setup);
        for (const Setup* s : all)
            if (s->ts) {
                std::string e = s->ts->geterror();
                if (!e.empty())
                    return Status::error("TextureSystem: " + e);
            }
        return {};
    }

}  // namespace

Status
run(const Options& o, const ProgressFn& progress, std::FILE* table_stream,
    Results& results)
{
    RunSetups setups;
    if (Status s = make_setups(o, setups); !s.ok())
        return s;
    std::unique_ptr<OutputDir> out;
    if (!o.out.empty()) {
        Expected<std::unique_ptr<OutputDir>> opened = OutputDir::open(o.out);
        if (!opened)
            return opened.status();
        out = std::move(*opened);
    }
    ScratchDir scratch;
    if (Status s = add_texture_systems(o, setups, scratch, progress); !s.ok())
        return s;

    for (const std::string& name : o.setups)
        if (Status s = measure_setup(setups.of(name), name, progress, results);
            !s.ok())
            return s;
    if (Status s = texture_system_errors(setups); !s.ok())
        return s;

    results.table = format_table(results.rows, format_header(setups.main));
    if (table_stream)
        std::fputs(results.table.c_str(), table_stream);
    if (out) {
        Status s = write_outputs(results, *out);
        if (s.ok())
            s = out->commit();
        if (!s.ok())
            return s;
        progress("wrote " + o.out
                 + "/table.txt, table.csv, profile.csv and images");
    }
    return {};
}

}  // namespace gardner::aa
