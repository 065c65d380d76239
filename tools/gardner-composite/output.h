// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The compositor's outputs, written so that no output file is ever partial
/// or clobbered by a failed run: each file is written to a temporary file in
/// its own folder and renamed into place only when every output of the run
/// has been written.  SIGINT, SIGTERM and SIGHUP remove the temporary
/// files; a run killed outright (SIGKILL, a crash) leaves its temporary,
/// `.NAME.tmp-PID-N`, which the next run of the same output removes once
/// process PID is gone.

#include "exr.h"

#include "gardner/status.h"

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/paramlist.h>
#include <OpenImageIO/typedesc.h>

#include <string>
#include <vector>

namespace gardner::composite {

/// One `-o` of the command line.
struct OutputFile {
    std::string path;    ///< as given
    bool exr = false;    ///< scene-linear OpenEXR, else display-referred
    std::string format;  ///< OpenImageIO format name: openexr, png, ...
    std::string temp;    ///< the temporary file while it is being written
};

/// The type of output `path` names by its extension (.exr, .png,
/// .jpg/.jpeg, .tif/.tiff, in any case) into `out.exr` and `out.format`:
/// OK, or why no writer takes it.  From the name alone, so that the
/// command line is checked before any file is read.
Status
output_type(const std::string& path, OutputFile& out);

/// Check `path` before anything is rendered: its output_type(), an
/// existing, writable folder, a name within the folder's length limit (the
/// temporary's name is cut to fit it).
/// With `probe`, the temporary is created and removed again (the folder
/// really takes a new file), and the temporaries of this output that a
/// killed run left (`.NAME.tmp-PID-N` whose process is gone) are removed.
/// OK, or the reason.
Status
plan_output(const std::string& path, OutputFile& out, bool probe = true);

/// The outputs of one run.  Files are written to temporaries; commit()
/// renames them all into place; the destructor removes whatever was not
/// committed.
class OutputSet {
public:
    explicit OutputSet(std::vector<OutputFile> files);
    ~OutputSet();
    OutputSet(const OutputSet&)            = delete;
    OutputSet& operator=(const OutputSet&) = delete;

    std::vector<OutputFile>& files() { return m_files; }

    /// Write the scene-linear image (see ExrImage::write()).
    Status write_exr(OutputFile& f, const ExrImage& image,
                     const std::string& compression,
                     const OIIO::ParamValueList& metadata,
                     const ExrHeaderExtras& extras);

    /// Write a display-referred image from premultiplied RGBA in [0, 1]:
    /// 8 bits for PNG and JPEG (JPEG without alpha), 16 for TIFF.
    Status write_display(OutputFile& f, const float* rgba, int width,
                         int height, const OIIO::ParamValueList& metadata);

    /// Rename every temporary into place: OK, or the first failure.
    Status commit();

private:
    Status write(OutputFile& f, const OIIO::ImageSpec& spec, const void* pixels,
                 OIIO::TypeDesc format);
    std::vector<OutputFile> m_files;
};

}  // namespace gardner::composite
