// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// gardner-bench: how fast the plane view is generated, against the paths
/// a user would otherwise take, measured in the same run.
///
///   gardner-bench [--res WxH] [--terms N] [--repeat N] [--isa NAME]
///
/// Cases, each on one thread over the same W×H pixel grid:
///   bulk     PlaneView::render, the separable bulk evaluator (T and TR),
///            its per-pixel sums on the instruction set `--isa` ...
///   bulk-sse2 ... and on SSE2, what a baseline x86-64 build runs without
///            run-time dispatch (same bits; not run with `--isa sse2`)
///   plugin1  the same image (`gardner:res=WxH:tile=none`, T and TR as
///            float) read whole through ImageInput::read_image() from the
///            gardner.imageio plug-in, in-process, on 1 thread (the
///            ImageInput's "threads" attribute) ...
///   plugin2  ... and on 2 threads; both when OIIO_LIBRARY_PATH reaches
///            the plug-in
///   plain    GardnerTexture::eval2d per pixel, the plain path (T and TR)
///   packet   the same pixels as `plain` through the packet evaluator
///            (GardnerTexture::eval2d_packet), a row at a time, on the
///            instruction set `--isa` (sse2, avx2, avx512f; default the
///            best this CPU runs)
///   sky      SkyView::render, the plug-in's `view=sky` with its default
///            camera (the `view` keys' defaults, keys.h), T and TR, each row's
///            hits in packets (GardnerTexture::eval2d_packet) ...
///   skyplain ... and SkyView::render_plain, eval2d per pixel; both with
///            the model's aa_ramp (and aa_widen), so with the removed
///            variance
///   composite1 gardner-composite's render of `--scene` (default
///            tools/scenes/bench500.json, 500 ellipsoids over sky planes) at
///            --res, packets, on 1 thread (no file written) ...
///   composite2 ... on 2 threads
///   compositeplain ... on 1 thread, every texture sample by eval2d/eval3d
///   libnoise libnoise's Perlin fBm with as many octaves as `terms`
///            (persistence 0.707, lacunarity 2: the same spectrum falloff),
///            when the build found libnoise
///   scene_read-N the scene reader (parse_scene, in memory) on a scene of
///            N ellipsoids, at two sizes, the second 4 times the first
/// Each case runs `repeat` times; the fastest run is reported in ns per
/// pixel, with the ratio of its time to the bulk path's; scene_read in ns
/// per ellipsoid, with the ratio of that to the smaller scene's (1 when
/// reading is linear in the size).  The plug-in's threshold is resolved
/// from `coverage`, the bulk case's is t1: the work per pixel is the same.
/// The options are command_line.h's, the cases run.cpp's.

#include "command_line.h"
#include "run.h"

#include "common/program.h"

#include <cstdio>
#include <string>

int
main(int argc, char** argv)
{
    using namespace gardner::bench;
    return gardner::tools::run_program<Options>(
        "gardner-bench", argc, argv, parse_command_line, [](const Options& o) {
            gardner::tools::add_plugin_paths();  // as gardner-composite finds it
            return run(o, stdout);
        });
}
