// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The background in the working space: a colour, a zenith-to-horizon
/// gradient, or a plate image (any file OpenImageIO reads, `gardner:` names
/// included) converted by OpenColorIO from its declared colour space, or
/// the one its metadata names.

#include "color.h"
#include "gardner/scene/render.h"
#include "gardner/scene/scene.h"

#include <cstdint>
#include <string>

namespace gardner::composite {

using namespace gardner::scene;  // the scene library, which the tool fronts

/// Build the background for a `width` × `height` render.  A plate of
/// another size is resized (OpenImageIO's default filter) to the frame.
/// A plate whose pixels, as float, would take more than `max_source_bytes`
/// is refused from its header, before any pixel is read.  OK, or the
/// error, naming its JSON path.
Status
prepare_background(const BackgroundDesc& desc, const ColorPipeline& color,
                   int width, int height, uint64_t max_source_bytes,
                   Background& out);

}  // namespace gardner::composite
