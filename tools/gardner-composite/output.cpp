// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "output.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <vector>

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace gardner::composite {

namespace {

    /// Temporary files to remove if the run is interrupted.  Plain arrays:
    /// the signal handler may only touch what is async-signal-safe.
    constexpr int kMaxTemps = 64;
    char g_temps[kMaxTemps][4096];
    std::atomic<int> g_ntemps { 0 };

    extern "C" void remove_temps_and_reraise(int sig)
    {
        int n = g_ntemps.load();
        for (int k = 0; k < n && k < kMaxTemps; ++k)
            if (g_temps[k][0])
                unlink(g_temps[k]);
        std::signal(sig, SIG_DFL);
        std::raise(sig);
    }

    void register_temp(const std::string& path)
    {
        static bool installed = false;
        if (!installed) {
            // Not for signals the caller ignores (nohup, background jobs).
            for (int sig : { SIGINT, SIGTERM, SIGHUP })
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

    void unregister_temp(const std::string& path)
    {
        for (int k = 0; k < g_ntemps.load() && k < kMaxTemps; ++k)
            if (path == g_temps[k])
                g_temps[k][0] = 0;
    }

    std::string lower(std::string s)
    {
        for (char& c : s)
            if (c >= 'A' && c <= 'Z')
                c = char(c - 'A' + 'a');
        return s;
    }

    /// The process of a temporary `.<stem>.tmp-<pid>-<n>` of output `base`
    /// (0 when `name` is not one): the stem is `base`, or its start when the
    /// name was cut to the folder's limit of `name_max` bytes.
    long temporary_pid(const std::string& name, const std::string& base,
                       size_t name_max)
    {
        if (name.size() < 2 || name[0] != '.')
            return 0;
        size_t tmp = name.rfind(".tmp-");
        if (tmp == std::string::npos || tmp < 1)
            return 0;
        std::string stem = name.substr(1, tmp - 1);
        bool ours        = stem == base
                    || (name.size() == name_max && stem.size() < base.size()
                        && base.compare(0, stem.size(), stem) == 0);
        if (!ours)
            return 0;
        // <pid>-<n>, digits only.
        const char* p = name.c_str() + tmp + 5;
        char* end;
        long pid = std::strtol(p, &end, 10);
        if (end == p || *end != '-' || !std::isdigit((unsigned char)end[1]))
            return 0;
        for (const char* q = end + 1; *q; ++q)
            if (!std::isdigit((unsigned char)*q))
                return 0;
        return pid > 0 ? pid : 0;
    }

    /// Remove what a killed run (SIGKILL, a crash, a power cut: nothing could
    /// clean up) left of output `base` in `dir`: its temporaries whose process
    /// no longer runs on this machine.  Each folder is listed once a run.
    void remove_stale_temporaries(const std::string& dir,
                                  const std::string& base, size_t name_max)
    {
        static std::map<std::string, std::vector<std::string>> listed;
        auto it = listed.find(dir);
        if (it == listed.end()) {
            std::vector<std::string> names;
            if (DIR* d = opendir(dir.c_str())) {
                while (struct dirent* e = readdir(d))
                    if (e->d_name[0] == '.' && std::strstr(e->d_name, ".tmp-"))
                        names.emplace_back(e->d_name);
                closedir(d);
            }
            it = listed.emplace(dir, std::move(names)).first;
        }
        for (std::string& name : it->second) {
            long pid = name.empty() ? 0 : temporary_pid(name, base, name_max);
            if (pid <= 0 || pid == long(getpid()))
                continue;
            if (kill(pid_t(pid), 0) == 0 || errno != ESRCH)
                continue;  // alive (or not ours to ask about): leave it
            std::string full = (dir == "/" ? "/" : dir + "/") + name;
            unlink(full.c_str());
            name.clear();
        }
    }

}  // namespace

Status
output_type(const std::string& path, OutputFile& out)
{
    size_t slash     = path.find_last_of('/');
    std::string base = slash == std::string::npos ? path
                                                  : path.substr(slash + 1);
    size_t dot       = base.find_last_of('.');
    std::string ext  = dot == std::string::npos ? "" : lower(base.substr(dot));
    if (ext == ".exr")
        out.exr = true, out.format = "openexr";
    else if (ext == ".png")
        out.format = "png";
    else if (ext == ".jpg" || ext == ".jpeg")
        out.format = "jpeg";
    else if (ext == ".tif" || ext == ".tiff")
        out.format = "tiff";
    else
        return Status::error(
            "unsupported output type '" + ext
            + "'; expected .exr (scene-linear) or .png, .jpg, .tif "
              "(display-referred)");
    if (base.size() <= ext.size())
        return Status::error("the file name is empty");
    return {};
}

Status
plan_output(const std::string& path, OutputFile& out, bool probe)
{
    out              = OutputFile();
    out.path         = path;
    size_t slash     = path.find_last_of('/');
    std::string dir  = slash == std::string::npos ? "." : path.substr(0, slash);
    std::string base = slash == std::string::npos ? path
                                                  : path.substr(slash + 1);
    if (dir.empty())
        dir = "/";
    if (Status why = output_type(path, out); !why.ok())
        return why;
    struct stat st;
    if (stat(dir.c_str(), &st) != 0)
        return Status::error("the folder '" + dir + "' does not exist");
    if (!S_ISDIR(st.st_mode))
        return Status::error("'" + dir + "' is not a folder");
    if (access(dir.c_str(), W_OK) != 0)
        return Status::error("the folder '" + dir + "' is not writable");
    if (stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
        return Status::error("is a folder");
    long name_max = pathconf(dir.c_str(), _PC_NAME_MAX);
    if (name_max <= 0)
        name_max = 255;
    if (base.size() > size_t(name_max))
        return Status::error("the file name is " + std::to_string(base.size())
                             + " bytes, more than the folder's limit of "
                             + std::to_string(name_max));
    // Hidden, in the same folder (so that rename() is atomic), and unique
    // to this process and output; the name is cut to fit the folder's
    // limit (remove_stale_temporaries() knows it).
    static std::atomic<int> counter { 0 };
    std::string suffix = ".tmp-" + std::to_string(getpid()) + "-"
                         + std::to_string(counter.fetch_add(1));
    std::string stem = base.substr(0,
                                   std::min(base.size(), size_t(name_max) - 1
                                                             - suffix.size()));
    out.temp = (slash == std::string::npos ? "" : path.substr(0, slash + 1))
               + "." + stem + suffix;
    if (out.temp.size() >= sizeof(g_temps[0]))
        return Status::error("the path is " + std::to_string(path.size())
                             + " bytes, too long to write (the limit is about "
                             + std::to_string(sizeof(g_temps[0]) - 32) + ")");
    if (!probe)
        return {};
    // Create the temporary and remove it: the folder takes a new file of
    // this name (a read-only file system, /proc, a quota say no here,
    // before anything is rendered).
    int fd = open(out.temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC,
                  0666);
    if (fd < 0)
        return Status::error("cannot create a file in the folder '" + dir
                             + "': " + std::strerror(errno));
    close(fd);
    unlink(out.temp.c_str());
    remove_stale_temporaries(dir, base, size_t(name_max));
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

Status
OutputSet::write(OutputFile& f, const OIIO::ImageSpec& spec, const void* pixels,
                 OIIO::TypeDesc format)
{
    auto out = OIIO::ImageOutput::create(f.format);
    if (!out)
        return Status::error("cannot create a " + f.format
                             + " writer: " + OIIO::geterror());
    register_temp(f.temp);
    if (!out->open(f.temp, spec) || !out->write_image(format, pixels)
        || !out->close()) {
        std::string why = out->geterror();
        return Status::error(why.empty() ? "the write failed" : why);
    }
    return {};
}

Status
OutputSet::write_exr(OutputFile& f, const ExrImage& image,
                     const std::string& compression,
                     const OIIO::ParamValueList& metadata,
                     const ExrHeaderExtras& extras)
{
    register_temp(f.temp);
    return image.write(f.temp, compression, metadata, extras);
}

Status
OutputSet::write_display(OutputFile& f, const float* rgba, int width,
                         int height, const OIIO::ParamValueList& metadata)
{
    bool jpeg           = f.format == "jpeg";
    OIIO::TypeDesc type = f.format == "tiff" ? OIIO::TypeDesc::UINT16
                                             : OIIO::TypeDesc::UINT8;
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

Status
OutputSet::commit()
{
    for (OutputFile& f : m_files) {
        if (f.temp.empty())
            continue;
        if (std::rename(f.temp.c_str(), f.path.c_str()) != 0)
            return Status::error(
                f.path + ": cannot rename the finished file into place: "
                + std::strerror(errno));
        unregister_temp(f.temp);
        f.temp.clear();
    }
    return {};
}

}  // namespace gardner::composite
