// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "report.h"

#include "cleanup.h"

#include <OpenImageIO/imageio.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sys/stat.h>
#include <unistd.h>

#include <dirent.h>

namespace gardner::aa {

namespace {

    std::string num(double v, const char* fmt = "%.4f")
    {
        if (std::isnan(v))
            return "-";
        char buf[64];
        std::snprintf(buf, sizeof(buf), fmt, v);
        return buf;
    }

    /// CSV numbers: full precision, empty when not measured.
    std::string csv(double v)
    {
        if (std::isnan(v))
            return "";
        char buf[64];
        std::snprintf(buf, sizeof(buf), "%.6g", v);
        return buf;
    }

    std::string pad(const std::string& s, size_t w, bool right = true)
    {
        if (s.size() >= w)
            return s + " ";
        std::string sp(w - s.size(), ' ');
        return right ? sp + s + " " : s + sp + " ";
    }

    const Row* find(const std::vector<Row>& rows, const std::string& name,
                    const std::string& mode)
    {
        for (const Row& r : rows)
            if (r.setup == name && r.mode == mode)
                return &r;
        return nullptr;
    }

    void remove_tree(const std::string& dir)
    {
        if (DIR* d = opendir(dir.c_str())) {
            while (dirent* e = readdir(d)) {
                std::string n = e->d_name;
                if (n != "." && n != "..")
                    std::remove((dir + "/" + n).c_str());
            }
            closedir(d);
        }
        rmdir(dir.c_str());
    }

}  // namespace

double
ratio_of(const std::vector<Row>& rows, const std::string& name, int c,
         const std::string& mode, const std::string& against,
         double (ChannelStats::*figure)() const)
{
    const Row* a = find(rows, name, mode);
    const Row* b = find(rows, name, against);
    if (!a || !b)
        return std::numeric_limits<double>::quiet_NaN();
    return (a->stats[c].*figure)() / (b->stats[c].*figure)();
}

TargetKind
target_kind(const std::string& setup)
{
    if (setup == "zoom")
        return TargetKind::Zoom;
    if (setup == "ellipsoids")
        return TargetKind::Ellipsoids;
    return TargetKind::Sky;  // sky, sky_rotated, the sweep skies
}

Target
rmse_target(TargetKind kind, int channel)
{
    switch (kind) {
    case TargetKind::Sky: return { "ts aniso", channel == 0 ? 0.5 : 0.9 };
    case TargetKind::Zoom: return { "ts aniso", 0.6 };
    case TargetKind::Ellipsoids:
        return { "none 4x4", channel == 0 ? 1.0 : 1.5 };
    }
    return {};
}

namespace {

    /// One target's figure, "rmse/ts aniso 0.42 (met, <= 0.5)", counted.
    struct Verdicts {
        int met = 0, missed = 0;
        std::string figure(const char* what, double v, double limit)
        {
            const char* verdict = "n/a";
            if (!std::isnan(v)) {
                bool ok = v <= limit;
                verdict = ok ? "met" : "MISSED";
                ++(ok ? met : missed);
            }
            return std::string(what) + " " + num(v, "%.2f") + " (" + verdict
                   + ", <= " + num(limit, "%g") + ")";
        }
    };

    /// A setup's lines of the targets: time, then per channel RMSE and
    /// (animated setups) flicker.
    std::string setup_targets(const std::vector<Row>& rows,
                              const std::string& sc, Verdicts& v)
    {
        const Row* def = find(rows, sc, kDefaultRow);
        const Row* ss  = find(rows, sc, "none 4x4");
        std::string t  = pad(sc, 12, false)
                        + v.figure("time/4x4",
                                   def->ns_per_pixel / ss->ns_per_pixel,
                                   kTimeTarget)
                        + "\n";
        for (int c = 0; c < kChannels; ++c) {
            Target target     = rmse_target(target_kind(sc), c);
            std::string label = target.against == "none 4x4" ? "4x4"
                                                             : target.against;
            t += pad(sc, 12, false) + pad(kChannelNames[c], 3, false)
                 + v.figure(("rmse/" + label).c_str(),
                            ratio_of(rows, sc, c, kDefaultRow, target.against,
                                     &ChannelStats::rmse),
                            target.limit);
            if (!std::isnan(def->stats[c].mean_flicker()))
                t += "  "
                     + v.figure("flicker/4x4",
                                ratio_of(rows, sc, c, kDefaultRow, "none 4x4",
                                         &ChannelStats::mean_flicker),
                                kFlickerTarget);
            t += "\n";
        }
        return t;
    }

}  // namespace

std::string
format_targets(const std::vector<Row>& rows)
{
    std::string t
        = "\nTargets (issue 22, docs/aa.md): the default ("
          + std::string(kDefaultRow)
          + ") at 1 spp, its RMSE over ts aniso's\non sky, sky_rotated and "
            "the sweep skies <= 0.5 on T, 0.9 on TR and S; on the zoom\n"
            "<= 0.6 on T, TR and S; on the ellipsoids over the 4x4 aa=none "
            "render's <= 1.0 on T,\n1.5 on TR and S; on every animated setup "
            "its flicker <= 0.8 of the 4x4 render's;\non every setup its "
            "time <= 1/8 of the 4x4 render's.\n\n";
    std::string seen;
    Verdicts v;
    for (const Row& r : rows) {
        if (seen.find("|" + r.setup + "|") != std::string::npos)
            continue;
        seen += "|" + r.setup + "|";
        if (find(rows, r.setup, kDefaultRow) && find(rows, r.setup, "none 4x4"))
            t += setup_targets(rows, r.setup, v);
    }
    return t + "targets met: " + std::to_string(v.met)
           + ", missed: " + std::to_string(v.missed) + "\n";
}

std::string
format_table(const std::vector<Row>& rows, const std::string& header)
{
    std::string t = header;
    t += "Errors against the reference over the pixels whose reference samples"
         " all saw one\nsurface; bands by the footprint in base periods, nu:"
         " near < 1/32 <= middle < 1/4\n<= far < 2 <= horizon (RMSE per "
         "band).  alias: RMS of the error power above\nNyquist (FFT).  "
         "flicker: mean |frame-to-frame change - the reference's|; pop: mean "
         "|its change\nfrom one frame to the next| (a jump shows, a gradual "
         "change does not).\n\n";
    std::string h = pad("setup", 11, false) + pad("ch", 3, false)
                    + pad("mode", 13, false) + pad("spp", 4) + pad("rmse", 7)
                    + pad("max", 6) + pad("near", 7) + pad("middle", 7)
                    + pad("far", 7) + pad("horizon", 7) + pad("alias", 7)
                    + pad("ns/px", 8) + pad("flicker", 7) + pad("pop", 7)
                    + "\n";
    t += h + std::string(h.size() - 1, '-') + "\n";
    for (int c = 0; c < kChannels; ++c) {
        std::string last_scene;
        for (const Row& r : rows) {
            if (r.reference) {
                if (c != 0)
                    continue;
                t += pad(r.setup, 11, false) + pad("all", 3, false)
                     + pad(r.mode, 13, false) + pad(std::to_string(r.spp), 4)
                     + std::string(8 + 7 + 8 * kBands + 8, ' ')
                     + pad(num(r.ns_per_pixel, "%.0f"), 8) + "\n";
                continue;
            }
            const ChannelStats& s = r.stats[c];
            t += pad(r.setup, 11, false) + pad(kChannelNames[c], 3, false)
                 + pad(r.mode, 13, false) + pad(std::to_string(r.spp), 4)
                 + pad(num(s.rmse()), 7) + pad(num(s.max, "%.3f"), 6);
            for (int b = 0; b < kBands; ++b)
                t += pad(num(s.band_rmse(b)), 7);
            t += pad(num(s.alias_rms()), 7)
                 + pad(num(r.ns_per_pixel, "%.0f"), 8)
                 + pad(num(s.mean_flicker()), 7) + pad(num(s.mean_pop()), 7)
                 + "\n";
        }
    }
    return t + format_targets(rows);
}

std::string
format_csv(const std::vector<Row>& rows)
{
    std::string t = "setup,channel,mode,spp,rmse,max";
    for (int b = 0; b < kBands; ++b)
        t += std::string(",rmse_") + kBandNames[b] + ",max_" + kBandNames[b]
             + ",pixels_" + kBandNames[b];
    t += ",alias_rms,ns_per_pixel,flicker,pop,frame_change,"
         "reference_frame_change\n";
    for (const Row& r : rows)
        for (int c = 0; c < kChannels; ++c) {
            if (r.reference && c > 0)
                continue;
            const ChannelStats& s = r.stats[c];
            t += r.setup + "," + (r.reference ? "all" : kChannelNames[c]) + ","
                 + r.mode + "," + std::to_string(r.spp);
            if (r.reference) {
                t += ",,";
                for (int b = 0; b < kBands; ++b)
                    t += ",,,";
                t += ",," + csv(r.ns_per_pixel) + ",,,,\n";  // no alias
                continue;
            }
            t += "," + csv(s.rmse()) + "," + csv(s.max);
            for (int b = 0; b < kBands; ++b)
                t += "," + csv(s.band_rmse(b)) + ","
                     + (s.band_n[b] ? csv(s.band_max[b]) : "") + ","
                     + std::to_string(s.band_n[b]);
            t += "," + csv(s.alias_rms()) + "," + csv(r.ns_per_pixel) + ","
                 + csv(s.mean_flicker()) + "," + csv(s.mean_pop()) + ","
                 + csv(s.mean_raw()) + "," + csv(s.mean_raw_ref()) + "\n";
        }
    return t;
}

std::string
format_profile(const std::vector<Row>& rows,
               const std::vector<std::pair<std::string, Bins>>& bins)
{
    std::string t = "setup,mode,channel,quantity,lo,hi,pixels,rmse\n";
    for (const Row& r : rows) {
        if (r.reference)
            continue;
        const Bins* b = nullptr;
        for (auto& sb : bins)
            if (sb.first == r.setup)
                b = &sb.second;
        if (!b)
            continue;
        for (int c = 0; c < kChannels; ++c) {
            const ChannelStats& s = r.stats[c];
            for (int k = 0; k < b->count && k < int(s.profile_n.size()); ++k) {
                if (!s.profile_n[k])
                    continue;
                t += r.setup + "," + r.mode + "," + kChannelNames[c] + ","
                     + b->quantity + "," + csv(b->edge(k)) + ","
                     + csv(b->edge(k + 1)) + ","
                     + std::to_string(s.profile_n[k]) + ","
                     + csv(std::sqrt(s.profile_sum2[k] / s.profile_n[k]))
                     + "\n";
            }
        }
    }
    return t;
}

Expected<std::unique_ptr<OutputDir>>
OutputDir::open(const std::string& dir)
{
    struct stat st;
    if (stat(dir.c_str(), &st) != 0) {
        if (mkdir(dir.c_str(), 0777) != 0)
            return Status::usage("option '--out': cannot create folder '" + dir
                                 + "': " + std::strerror(errno));
    } else if (!S_ISDIR(st.st_mode)) {
        return Status::usage("option '--out': '" + dir
                             + "' exists and is not a folder");
    }
    std::unique_ptr<OutputDir> out(new OutputDir);
    out->m_dir     = dir;
    std::string tp = dir + "/.gardner-aa.XXXXXX";
    std::vector<char> buf(tp.begin(), tp.end());
    buf.push_back('\0');
    if (!mkdtemp(buf.data()))
        return Status::usage("option '--out': cannot write in '" + dir
                             + "': " + std::strerror(errno));
    out->m_stage = buf.data();
    cleanup_register(out->m_stage);
    return out;  // moved into the Expected (implicit move, C++17)
}

OutputDir::~OutputDir() { remove_tree(m_stage); }

std::string
OutputDir::scratch(const std::string& name) const
{
    return m_stage + "/" + name;
}

Status
OutputDir::write_text(const std::string& name, const std::string& text)
{
    std::string path = scratch(name);
    cleanup_register(path);
    std::ofstream f(path, std::ios::binary);
    f << text;
    f.close();
    if (!f)
        return Status::error("cannot write '" + path + "'");
    m_files.push_back(name);
    return {};
}

Status
OutputDir::write_image(const std::string& name,
                       const std::vector<std::string>& channels, int width,
                       int height, const std::vector<float>& pixels)
{
    std::string path = scratch(name);
    cleanup_register(path);
    auto out = OIIO::ImageOutput::create(path);
    if (!out)
        return Status::error("cannot write '" + path
                             + "': " + OIIO::geterror());
    OIIO::ImageSpec spec(width, height, int(channels.size()),
                         OIIO::TypeDesc::FLOAT);
    spec.channelnames = channels;
    spec.attribute("compression", "zip");
    spec.attribute("Software", "gardner-aa");
    if (!out->open(path, spec)
        || !out->write_image(OIIO::TypeDesc::FLOAT, pixels.data())
        || !out->close())
        return Status::error("cannot write '" + path + "': " + out->geterror());
    m_files.push_back(name);
    return {};
}

Status
OutputDir::commit()
{
    for (const std::string& f : m_files)
        if (std::rename(scratch(f).c_str(), (m_dir + "/" + f).c_str()) != 0)
            return Status::error("cannot move '" + f + "' into '" + m_dir
                                 + "': " + std::strerror(errno));
    m_files.clear();
    return {};
}

}  // namespace gardner::aa
