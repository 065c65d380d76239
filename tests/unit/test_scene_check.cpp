// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// A misspelt key is named with the closest accepted one (util/suggest.h),
// in every object of a scene, before a key it was meant for is missed;
// every key of the whole scene is checked before any layer generates its
// ellipsoids; a field estimated too large is refused before it is placed.

#include "gardner/scene/cloud_layers.h"
#include "gardner/scene/json_reader.h"
#include "gardner/scene/scene.h"

#include "gardner/cluster.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace gardner;
using namespace gardner::scene;

namespace {

/// A scene with every section and every type of layer; each object a
/// misspelling is tried in has a key to misspell.
Json
full_scene()
{
    return Json::parse(R"({
      "camera": {"position": [0, -8000, 600], "look_at": [0, 0, 1500],
                 "vfov": 50, "resolution": [32, 18]},
      "sun": {"azimuth": 30, "elevation": 40},
      "background": {"gradient": {"zenith": [0.1, 0.2, 0.5],
                                  "horizon": [0.5, 0.6, 0.7]}},
      "haze": {"visibility": 40000},
      "color": {"display": "sRGB - Display"},
      "layers": [
        {"name": "sky", "type": "plane", "altitude": 8000, "gain": 0.6},
        {"name": "blobs", "type": "ellipsoids",
         "ellipsoids": [{"center": [0, 0, 1500], "radii": [400, 300, 200]}]},
        {"name": "cu", "type": "cluster", "position": [0, 3000],
         "altitude": 1200, "footprint": 1500},
        {"name": "cuf", "type": "field", "region": [-3000, 0, 3000, 6000],
         "altitude": 1000, "cover": 0.2, "sizes": [400, 1200]},
        {"name": "ground", "type": "ground", "texture_rotation": 10}
      ]
    })");
}

/// parse_scene().message() of `j`.
std::string
parse(const Json& j)
{
    Scene scene;
    return parse_scene(j.dump(), "", scene).message();
}

/// `object[from]` renamed `to`.
void
rename_key(Json& object, const std::string& from, const std::string& to)
{
    REQUIRE(object.contains(from));
    object[to] = object[from];
    object.erase(from);
}

}  // namespace

TEST_CASE("Scene keys: the full scene reads", "[scene][suggest]")
{
    CHECK(parse(full_scene()) == "");
}

TEST_CASE("Scene keys: a misspelt key is named with the closest accepted "
          "one, in every object, before a key it stands for is missed",
          "[scene][suggest]")
{
    struct Case {
        const char* pointer;  ///< the object, as a JSON pointer
        const char *key, *typo;
        const char* path;  ///< the message's path of the object
    };
    for (const Case& c : {
             Case { "", "layers", "layer", "" },  // required
             Case { "", "camera", "camrea", "" },
             Case { "/camera", "position", "postion", "camera" },  // required
             Case { "/camera", "look_at", "lookat", "camera" },
             Case { "/sun", "elevation", "elevaton", "sun" },
             Case { "/background", "gradient", "gradeint", "background" },
             Case { "/background/gradient", "zenith", "zenit",
                    "background.gradient" },
             Case { "/haze", "visibility", "visiblity", "haze" },  // required
             Case { "/color", "display", "dispaly", "color" },
             Case { "/layers/0", "name", "nmae", "layers[0]" },  // required
             Case { "/layers/0", "altitude", "altitdue", "layers[0]" },
             Case { "/layers/0", "gain", "gian", "layers[0]" },  // model key
             Case { "/layers/1", "ellipsoids", "ellipsoid", "layers[1]" },
             Case { "/layers/1/ellipsoids/0", "center", "centre",
                    "layers[1].ellipsoids[0]" },  // required
             Case { "/layers/1/ellipsoids/0", "radii", "raddi",
                    "layers[1].ellipsoids[0]" },
             Case { "/layers/2", "position", "positon", "layers[2]" },
             Case { "/layers/2", "footprint", "footprnt", "layers[2]" },
             Case { "/layers/3", "region", "regoin", "layers[3]" },
             Case { "/layers/3", "cover", "covr", "layers[3]" },
             Case { "/layers/3", "sizes", "size", "layers[3]" },
             Case { "/layers/4", "texture_rotation", "texture_rotaton",
                    "layers[4]" },
             Case { "/layers/4", "type", "tpye", "layers[4]" },
         }) {
        CAPTURE(c.pointer, c.typo);
        Json j = full_scene();
        rename_key(j[Json::json_pointer(c.pointer)], c.key, c.typo);
        std::string where = child_path(c.path, c.typo);
        std::string err   = parse(j);
        CHECK(err.rfind(where + ": unknown key '" + c.typo + "'; did you mean '"
                            + c.key + "'? Expected one of ",
                        0)
              == 0);
        // The list after it names the key.
        CHECK(err.find(std::string(c.key), where.size() + 40)
              != std::string::npos);
    }
    // A key near no accepted one: named, with the list.
    Json j           = full_scene();
    j["sun"]["glow"] = 1;
    CHECK(parse(j)
          == "sun.glow: unknown key 'glow'; expected one of "
                 + scene_key_list("sun"));
}

TEST_CASE("Scene keys: a misspelt keyframe key is named with the closest",
          "[scene][suggest]")
{
    Json j                 = full_scene();
    j["layers"][0]["gain"] = Json::parse(
        R"({"keyframes": [[0, 0.5], [1, 0.6]], "interpolaton": "step"})");
    CHECK(parse(j)
          == "layers[0].gain.interpolaton: unknown key 'interpolaton'; did you "
             "mean 'interpolation'? Expected one of keyframes, interpolation");
    // Without its `keyframes` it is no keyframed value: the misspelt key is
    // named, not the object as a value.
    j["layers"][0]["gain"] = Json::parse(
        R"({"keyframe": [[0, 0.5], [1, 0.6]]})");
    CHECK(parse(j)
          == "layers[0].gain.keyframe: unknown key 'keyframe'; did you mean "
             "'keyframes'? Expected one of keyframes, interpolation");
    Json k              = full_scene();
    k["camera"]["vfov"] = Json::parse(R"({"keyframs": [[0, 40]]})");
    CHECK(parse(k).rfind("camera.vfov.keyframs: unknown key 'keyframs'; did "
                         "you mean 'keyframes'?",
                         0)
          == 0);
    Json e                                   = full_scene();
    e["layers"][1]["ellipsoids"][0]["radii"] = Json::parse(
        R"({"keyfarmes": [[0, [1, 1, 1]]]})");
    CHECK(parse(e).rfind("layers[1].ellipsoids[0].radii.keyfarmes: unknown "
                         "key 'keyfarmes'; did you mean 'keyframes'?",
                         0)
          == 0);
    // An object of other keys is left to the value's reader.
    Json o                 = full_scene();
    o["layers"][0]["gain"] = Json::parse(R"({"x": 1})");
    CHECK(parse(o).rfind("layers[0].gain: {\"x\":1} is not a number", 0) == 0);
}

TEST_CASE("Scene keys: a typo in a late layer is found before an earlier "
          "field is generated",
          "[scene][suggest]")
{
    // A field of some 60000 ellipsoids (under the limit), then a typo.
    Json j          = full_scene();
    Json& field     = j["layers"][3];
    field["region"] = { -15000, -15000, 15000, 15000 };
    field["cover"]  = 0.3;
    field["sizes"]  = { 50, 3000 };
    rename_key(j["layers"][4], "texture_rotation", "texture_rotaton");
    const size_t before = generated_ellipsoid_count();
    CHECK(parse(j).rfind("layers[4].texture_rotaton: unknown key", 0) == 0);
    CHECK(generated_ellipsoid_count() == before);
    // The witness: without the typo the field is generated.
    rename_key(j["layers"][4], "texture_rotaton", "texture_rotation");
    Scene scene;
    REQUIRE(parse_scene(j.dump(), "", scene).message() == "");
    const size_t generated = scene.layers[2].ellipsoids.size()
                             + scene.layers[3].ellipsoids.size();
    CHECK(scene.layers[3].ellipsoids.size() > 20000);
    CHECK(generated_ellipsoid_count() == before + generated);
}

TEST_CASE("Scene fields: a field estimated over the limit is refused before "
          "any cluster is placed, and before an earlier layer's are built",
          "[scene][cluster]")
{
    // The 668-byte scene of issue 24: sizes [4, 1200] (for [400, 1200]).
    Json j          = full_scene();
    Json& field     = j["layers"][3];
    field["region"] = { -2500, -2500, 2500, 2500 };
    field["cover"]  = 0.3;
    field["sizes"]  = { 4, 1200 };
    FieldShape shape;
    shape.min             = { -2500, -2500 };
    shape.max             = { 2500, 2500 };
    shape.base            = 1000;
    shape.cover           = 0.3;
    shape.size_min        = 4;
    shape.size_max        = 1200;
    const double estimate = estimate_field_ellipsoids(shape);
    REQUIRE(estimate > kMaxLayerEllipsoids);
    const size_t before = generated_ellipsoid_count();
    CHECK(parse(j)
          == "layers[3]: the field would hold about "
                 + std::to_string(int64_t(estimate + 0.5))
                 + " ellipsoids (estimated from its region, cover, sizes and "
                   "density), more than the limit of 100000 a layer may "
                   "hold; shrink the region, lower the cover or the density, "
                   "or raise the smaller of the sizes");
    CHECK(generated_ellipsoid_count() == before);  // layers[2]'s neither
}

TEST_CASE("Scene fields: a value refused in a late layer is refused before "
          "an earlier field is generated",
          "[scene][cluster]")
{
    Json j                 = full_scene();
    j["layers"][4]["gain"] = 1.5;
    const size_t before    = generated_ellipsoid_count();
    CHECK(parse(j).rfind("layers[4].gain: 1.5 is out of range", 0) == 0);
    CHECK(generated_ellipsoid_count() == before);
}

TEST_CASE("Scene fields: a layer's estimate is kept for -v", "[scene][cluster]")
{
    Scene scene;
    REQUIRE(parse_scene(full_scene().dump(), "", scene).message() == "");
    // A cluster's is its count, exactly.
    CHECK(scene.layers[2].estimated_ellipsoids
          == double(scene.layers[2].ellipsoids.size()));
    const double e = scene.layers[3].estimated_ellipsoids;
    const double n = double(scene.layers[3].ellipsoids.size());
    CHECK(e >= n / 2);
    CHECK(e <= n * 2);
    CHECK(scene.layers[0].estimated_ellipsoids == 0);
}
