// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "gardner/keys.h"
#include "gardner/scene/scene.h"

#include "gardner_name.h"
#include "setups.h"

int
main(int argc, char* argv[])
{
    // Every reader's key table registered before any test looks a key up
    // by section (find_key(), key_table()): the model's, the plug-in's view
    // keys, the scene's and gardner-aa's, in the documents' order.
    gardner::model_key_table();
    gardner::view_key_table();
    gardner::scene::scene_key_table();
    gardner::aa::aa_key_table();
    return Catch::Session().run(argc, argv);
}
