// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// client KEY=VALUE... X Y: T (eq. 3) of the plane texture at world (X, Y),
// unfiltered, printed with 17 digits; the keys are model keys.
#include <gardner/params.h>
#include <gardner/texture.h>

#include <cstdio>
#include <cstdlib>
#include <string>

int
main(int argc, char** argv)
{
    if (argc < 3) {
        std::fprintf(stderr, "usage: client [key=value ...] X Y\n");
        return 2;
    }
    gardner::ModelParams params;
    for (int i = 1; i < argc - 2; ++i) {
        std::string kv  = argv[i];
        size_t eq       = kv.find('=');
        std::string err = gardner::set_param(params, kv.substr(0, eq),
                                             eq == std::string::npos
                                                 ? std::string()
                                                 : kv.substr(eq + 1));
        if (!err.empty()) {
            std::fprintf(stderr, "client: %s\n", err.c_str());
            return 1;
        }
    }
    std::string err;
    auto tex = gardner::GardnerTexture::Create(params.texture, &err);
    if (!tex) {
        std::fprintf(stderr, "client: %s\n", err.c_str());
        return 1;
    }
    double X = std::strtod(argv[argc - 2], nullptr);
    double Y = std::strtod(argv[argc - 1], nullptr);
    std::printf("%.17g\n", tex->eval2d(X, Y, gardner::Footprint()));
    return 0;
}
