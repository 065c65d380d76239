// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The model's parameters (model.md §3-7), with the model's names and
/// defaults, and the one place where they are parsed from text and
/// validated against their ranges in the key table (keys.h).  The plug-in's
/// names, preset files and scene files all set parameters through
/// set_param(), so a value means the same thing and is refused with the
/// same message everywhere.

#include "gardner/keys.h"

#include <glm/vec3.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gardner {

/// model.md §5.3: how each term's weight follows from its phase rate.
enum class AAMode { None, Truncate, Fade, Box };

/// How a term's phase modulation (eq. 6, 7) is antialiased (model.md §5.2).
/// `Sidebands`, the default (revision 3, texture.h), weights every
/// Jacobi-Anger sideband of a term by its own wave vector.  `Filter`
/// (revision 2) weights the carrier by its own frequency and filters only
/// the modulation's sidebands, keeping the carrier J₀(β)·sin a.  `Carson`
/// is the first revision: the modulation counts in the term's rate, so the
/// whole term goes when it wobbles faster than Nyquist.
enum class AAPhase { Carson, Filter, Sidebands };

/// model.md §5.5: how translucency (eq. 9, 11) follows from a filtered T.
/// `Expect`, the default (revision 3), is the ramp's expectation over the
/// variance the filter removed, `Widen` (revision 2) the ramp widened by
/// `aa_widen`, `None` eq. 9/11 on the filtered T.
enum class AARamp { Expect, Widen, None };

constexpr int kMaxTerms     = 16;  ///< largest explicit `terms`
constexpr int kAutoMaxTerms = 24;  ///< model.md §5.4: `terms=auto` stops by then
constexpr int kAutoKTerms = 16;  ///< model.md §5.4: K uses the first 16 terms

/// model.md §3-4: the texture function.
struct TextureParams {
    int terms         = 6;  ///< n; 0 stands for `auto` (model.md §5.4)
    double fx         = 1;  ///< base frequency, cycles per unit
    double fy         = 1;
    double lacunarity = 2;                   ///< eq. 4
    double c1         = 1;                   ///< eq. 5
    double gain       = 0.707;               ///< eq. 5, C(i+1)/C(i)
    std::optional<double> t0;                ///< unset: `auto` = ΣCi
    double phase  = 1.57079632679489661923;  ///< eq. 6, π/2
    double zphase = 3.14159265358979323846;  ///< eq. 7, π
    uint64_t seed = 0;  ///< 0: the paper's texture (all phases 0)
    glm::dvec3 offset { 0.0 };
    double time = 0;          ///< model.md §4, seconds
    glm::dvec3 wind { 0.0 };  ///< units per second
    double evolve    = 0;     ///< radians per second
    AAMode aa        = AAMode::Box;
    double aa_cutoff = 1;                   ///< q of model.md §5.3
    AAPhase aa_phase = AAPhase::Sidebands;  ///< model.md §5.2: see AAPhase
};

/// model.md §6: shading, eq. 8.
struct ShadingParams {
    double ambient   = 0.5;
    double texmix    = 0.4;
    double specmix   = 0.25;
    double shininess = 8;
    glm::dvec3 color { 1.0 };
};

/// model.md §7: translucency, eq. 9 and 11.
struct TranslucencyParams {
    double t1 = 0.25;
    double t2 = 0.45;
    double d  = 0.25;
    std::optional<double> coverage;  ///< when set, T1 is solved from it
    /// model.md §5.5: k of eq. 9 and 11 with D widened by the variance
    /// the antialiasing weights removed (shading.h, widen_ramp()); 0 is
    /// eq. 9 and 11 exactly.
    double aa_widen = 12;
    AARamp aa_ramp  = AARamp::Expect;  ///< model.md §5.5: see AARamp
};

/// Every model parameter, grouped as the model groups them.
struct ModelParams {
    TextureParams texture;
    ShadingParams shading;
    TranslucencyParams translucency;
};

/// True when `key` names a model parameter (a model name).
bool
is_model_key(std::string_view key);

/// Parse `value` as parameter `key` and store it in `params`, or fail with
/// a message that names the key, quotes the value and says what is
/// accepted, e.g.
/// "key 'gain': '1.5' is out of range; expected a number in (0, 1)".
Status
set_param(ModelParams& params, std::string_view key, std::string_view value);

/// As set_param(), for a reader that names the key and shows the value in
/// its own way (a scene: the JSON path and the JSON value): OK, or the
/// refusal() (keys.h) that says why `value` is refused and what is
/// accepted, for refusal_text().  Unknown keys are refused too.
Status
set_param_checked(ModelParams& params, std::string_view key,
                  std::string_view value);

/// Every model parameter as (model name, value as text), in the model's order;
/// `auto` values print as `auto`.  set_param() reads each one back to the
/// same value.
std::vector<std::pair<std::string, std::string>>
param_strings(const ModelParams& params);

/// The names of the model parameters, in the model's order.
std::vector<std::string>
model_keys();

/// "name=value name=value ..." for log lines and metadata.
std::string
to_string(const ModelParams& params);

const char*
aa_mode_name(AAMode mode);

const char*
aa_phase_name(AAPhase mode);

const char*
aa_ramp_name(AARamp mode);

}  // namespace gardner

namespace gardner {

/// Check a parameter set built in code against the same ranges set_param()
/// enforces (each value is printed and read back through set_param()):
/// OK, or the first failure.
Status
validate(const ModelParams& params);

}  // namespace gardner
