// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "output.h"

#include <OpenImageIO/imageio.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace gardner::composite {

namespace {

/// Temporary files to remove if the run is interrupted.  Plain arrays:
/// the signal handler may only touch what is async-signal-safe.
constexpr int kMaxTemps = 64;
char g_temps[kMaxTemps][4096];
std::atomic<int> g_ntemps {0};

extern "C" void
remove_temps_and_reraise(int sig)
{
    int n = g_ntemps.load();
    for (int k = 0; k < n && k < kMaxTemps; ++k)
        if (g_temps[k][0])
            unlink(g_temps[k]);
    std::signal(sig, SIG_DFL);
    std::raise(sig);
}

void
register_temp(const std::string& path)
{
    static bool installed = false;
    if (!installed) {
        // Not for signals the caller ignores (nohup, background jobs).
        for (int sig : {SIGINT, SIGTERM, SIGHUP})
            if (std::signal(sig, remove_temps_and_reraise) == SIG_IGN)
                std::signal(sig, SIG_IGN);
        installed = true;
    }
    int k = g_ntemps.load();
    if (k >= kMaxTemps || path.size() >= sizeof(g_temps[0]))
        return;
    std::memcpy(g_temps[k], path.c_str(), path.size() + 1);
    g_ntemps.store(k + 1);
}

void
unregister_temp(const std::string& path)
{
    for (int k = 0; k < g_ntemps.load() && k < kMaxTemps; ++k)
        if (path == g_temps[k])
            g_temps[k][0] = 0;
}

std::string
lower(std::string s)
{
    for (char& c : s)
        if (c >= 'A' && c <= 'Z')
            c = char(c - 'A' + 'a');
    return s;
}

} // namespace

std::string
plan_output(const std::string& path, OutputFile& out)
{
    out             = OutputFile();
    out.path        = path;
    size_t slash    = path.find_last_of('/');
    std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
    std::string base
        = slash == std::string::npos ? path : path.substr(slash + 1);
    if (dir.empty())
        dir = "/";
    size_t dot      = base.find_last_of('.');
    std::string ext = dot == std::string::npos ? "" : lower(base.substr(dot));
    if (ext == ".exr")
        out.exr = true, out.format = "openexr";
    else if (ext == ".png")
        out.format = "png";
    else if (ext == ".jpg" || ext == ".jpeg")
        out.format = "jpeg";
    else if (ext == ".tif" || ext == ".tiff")
        out.format = "tiff";
    else
        return "unsupported output type '" + ext
               + "'; expected .exr (scene-linear) or .png, .jpg, .tif "
                 "(display-referred)";
    if (base.size() <= ext.size())
        return "the file name is empty";
    struct stat st;
    if (stat(dir.c_str(), &st) != 0)
        return "the folder '" + dir + "' does not exist";
    if (!S_ISDIR(st.st_mode))
        return "'" + dir + "' is not a folder";
    if (access(dir.c_str(), W_OK) != 0)
        return "the folder '" + dir + "' is not writable";
    if (stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
        return "is a folder";
    static std::atomic<int> counter {0};
    // Hidden, in the same folder (so that rename() is atomic), and unique
    // to this process and output.
    out.temp = (slash == std::string::npos ? "" : path.substr(0, slash + 1))
               + "." + base + ".tmp-" + std::to_string(getpid()) + "-"
               + std::to_string(counter.fetch_add(1));
    return {};
}

OutputSet::OutputSet(std::vector<OutputFile> files)
    : m_files(std::move(files))
{
}

OutputSet::~OutputSet()
{
    for (OutputFile& f : m_files)
        if (!f.temp.empty()) {
            std::remove(f.temp.c_str());
            unregister_temp(f.temp);
        }
}

std::string
OutputSet::write(OutputFile& f, const OIIO::ImageSpec& spec, const void* pixels,
                 OIIO::TypeDesc format)
{
    auto out = OIIO::ImageOutput::create(f.format);
    if (!out)
        return "cannot create a " + f.format + " writer: " + OIIO::geterror();
    register_temp(f.temp);
    if (!out->open(f.temp, spec) || !out->write_image(format, pixels)
        || !out->close()) {
        std::string why = out->geterror();
        return why.empty() ? "the write failed" : why;
    }
    return {};
}

std::string
OutputSet::write_exr(OutputFile& f, const ExrImage& image,
                     const std::string& compression,
                     const OIIO::ParamValueList& metadata,
                     const std::string& working_space)
{
    register_temp(f.temp);
    return image.write(f.temp, compression, metadata, working_space);
}

std::string
OutputSet::write_display(OutputFile& f, const float* rgba, int width,
                         int height, const OIIO::ParamValueList& metadata)
{
    bool jpeg = f.format == "jpeg";
    OIIO::TypeDesc type
        = f.format == "tiff" ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8;
    OIIO::ImageSpec spec(width, height, jpeg ? 3 : 4, type);
    spec.extra_attribs = metadata;
    if (jpeg) {
        spec.attribute("CompressionQuality", 95);
        std::vector<float> rgb(size_t(width) * height * 3);
        for (size_t p = 0; p < size_t(width) * height; ++p)
            for (int c = 0; c < 3; ++c)
                rgb[3 * p + c] = rgba[4 * p + c];
        return write(f, spec, rgb.data(), OIIO::TypeFloat);
    }
    return write(f, spec, rgba, OIIO::TypeFloat);
}

std::string
OutputSet::commit()
{
    for (OutputFile& f : m_files) {
        if (f.temp.empty())
            continue;
        if (std::rename(f.temp.c_str(), f.path.c_str()) != 0)
            return f.path + ": cannot rename the finished file into place: "
                   + std::strerror(errno);
        unregister_temp(f.temp);
        f.temp.clear();
    }
    return {};
}

} // namespace gardner::composite
