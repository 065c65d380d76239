// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// gardner.imageio: an OpenImageIO input plug-in that serves Gardner cloud
/// textures as pseudo-files (`gardner:res=512x256:seed=3`, or a `.gardner`
/// preset file, `cumulus.gardner?seed=3` overriding its keys).
///
/// The image is generated, never stored: each read renders the requested
/// region straight into the caller's buffer, at the footprint of its MIP
/// level (model.md §8), so a virtual texture of any size opens at once and
/// serves any tile.  Every pixel depends only on its level, column and row,
/// so tiles, scanlines and thread counts all give the same bits.
///
/// Thread safety: open(), close() and seek_subimage() change state and
/// take the ImageInput's lock; reads take it too, and render from the
/// immutable state built by open(), splitting large regions over
/// OpenImageIO's thread pool.  The plane view's tables (PlaneTables) are
/// the one state reads share; they have their own lock.
///
/// Levels above 4096×4096 pixels are tiled (64×64) unless the name gives
/// `tile`, so that ImageCache and TextureSystem stream a large texture.

#include "gardner_name.h"

#include "gardner/camera.h"
#include "gardner/plane_view.h"
#include "gardner/shading.h"
#include "gardner/sky_view.h"
#include "gardner/texture.h"
#include "gardner/version.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/hash.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/parallel.h>
#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <climits>
#include <cstdio>
#include <cstring>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <type_traits>
#include <vector>

OIIO_PLUGIN_NAMESPACE_BEGIN

namespace {

/// The most distinct messages report_dropped_error() remembers, and the
/// most characters of one it writes: a host lives on, and names are the
/// host's input, so neither may grow with what it is given.
constexpr size_t kMaxReportedMessages = 1024;
constexpr size_t kMaxReportedChars    = 1024;

/// `message` cut to kMaxReportedChars, keeping its start (the key) and its
/// end (what is expected) and saying how much was left out.
std::string
shortened(const std::string& message)
{
    if (message.size() <= kMaxReportedChars)
        return message;
    const size_t half = kMaxReportedChars / 2;
    return message.substr(0, half) + " [... "
           + std::to_string(message.size() - 2 * half) + " characters ...] "
           + message.substr(message.size() - half);
}

/// OpenImageIO 2.4's hosts drop a reader's message for a name that is not
/// a file on disk: the try-all-readers path that `gardner:` names take
/// discards it, and oiiotool reports any unreadable name that does not
/// exist as "File does not exist".  So when valid_file() or open() refuses
/// a Gardner name that is not a file, the message is also written to
/// stderr, once per message while at most kMaxReportedMessages are
/// remembered (by 64-bit hash, so a long name costs 8 bytes; when the set
/// is full it starts again, and a message may then be written again), so
/// that a user sees which key was wrong.  (A preset file named alone,
/// `cumulus.gardner`, is a file: its errors reach the host through
/// errorfmt() alone.)
void
report_dropped_error(const std::string& name, const std::string& message)
{
    if (Filesystem::exists(name))
        return;
    static std::mutex mutex;
    static std::set<uint64_t> reported;
    const uint64_t key = uint64_t(Strutil::strhash(message));
    std::lock_guard<std::mutex> lock(mutex);
    if (reported.size() >= kMaxReportedMessages)
        reported.clear();
    if (reported.insert(key).second)
        std::fprintf(stderr, "%s\n", shortened(message).c_str());
}

/// resolve_t1() solves `coverage` from 65536 texture samples; ImageCache
/// reopens files after eviction, so the result is kept per fingerprint to
/// keep open() cheap.
double
cached_t1(const std::string& fingerprint, const gardner::ModelParams& model)
{
    static std::mutex mutex;
    static std::map<std::string, double> cache;
    {
        std::lock_guard<std::mutex> lock(mutex);
        auto found = cache.find(fingerprint);
        if (found != cache.end())
            return found->second;
    }
    double T1 = gardner::resolve_t1(model.texture, model.translucency);
    std::lock_guard<std::mutex> lock(mutex);
    cache.emplace(fingerprint, T1);
    return T1;
}

/// One resolved key as a typed attribute `gardner:KEY`, so that hosts read
/// numbers as numbers: an integer key's value (terms, mip, tileable) an
/// int, and `seed` a uint64, as seeds are 64-bit and every one must read
/// back exactly; one number a double, three a double vector (a colour for
/// `color` and `sun_color`), four (the window) a double[4].  Doubles, not
/// floats: each is the value the texture was built with, so an attribute
/// reads back as exactly the number the key's text gives.  A word
/// (preset, view, channels, type, aa, aa_phase, and `auto`, `unset`,
/// `none`) and a `WxH` size (res, tile: the spec's width and tile sizes
/// carry the numbers) stay text.
void
add_key_attribute(ImageSpec& spec, const gardner::KeyValue& kv)
{
    const std::string name = "gardner:" + kv.key;
    const std::string& v   = kv.value;
    if (kv.key == "seed") {
        uint64_t seed = 0;
        auto r        = std::from_chars(v.data(), v.data() + v.size(), seed);
        if (r.ec == std::errc() && r.ptr == v.data() + v.size()) {
            spec.attribute(name, TypeDesc::UINT64, &seed);
            return;
        }
    } else if (kv.key == "terms" || kv.key == "mip" || kv.key == "tileable") {
        int64_t n = 0;
        if (gardner::parse_integer(v, n).ok() && n >= INT_MIN && n <= INT_MAX) {
            spec.attribute(name, int(n));
            return;
        }
    } else {
        const int count = 1 + int(std::count(v.begin(), v.end(), ','));
        double d[4];
        if ((count == 1 || count == 3 || count == 4)
            && gardner::parse_numbers(v, count, d).ok()) {
            const bool colour = kv.key == "color" || kv.key == "sun_color";
            TypeDesc type     = count == 1 ? TypeDesc(TypeDesc::DOUBLE)
                                : count == 4
                                    ? TypeDesc(TypeDesc::DOUBLE, 4)
                                    : TypeDesc(TypeDesc::DOUBLE, TypeDesc::VEC3,
                                           colour ? TypeDesc::COLOR
                                                      : TypeDesc::VECTOR);
            spec.attribute(name, type, d);
            return;
        }
    }
    spec.attribute(name, v);
}

TypeDesc
native_type(gardner::PixelType t)
{
    switch (t) {
    case gardner::PixelType::Float: return TypeFloat;
    case gardner::PixelType::Half: return TypeHalf;
    case gardner::PixelType::UInt16: return TypeUInt16;
    case gardner::PixelType::UInt8: return TypeUInt8;
    }
    return TypeFloat;
}

/// Levels of at most this many pixels are scanline images unless the name
/// gives `tile`; larger ones are served as kDefaultTile × kDefaultTile
/// tiles, so that ImageCache and TextureSystem stream them a tile at a
/// time (and in parallel) rather than holding a level as one tile.
constexpr int64_t kMaxUntiledPixels = int64_t(4096) * 4096;
constexpr int kDefaultTile          = 64;

/// The plane view of each MIP level and its column and row tables, in
/// aligned blocks of PlaneView::kBlock columns or rows, made on first use
/// and shared by every read, tile and thread of one opened image.  A
/// table depends only on its level and block, so reads from it give the
/// same bits as a table made for the read alone.  At most kMaxBytes of
/// tables are kept (the oldest made are dropped first); a table in use
/// outlives its dropping through its shared_ptr.
class PlaneTables {
public:
    static constexpr size_t kMaxBytes = size_t(64) << 20;

    /// The view of level `m` of `levels`, made by `make` on first use.
    template<class Make>
    const gardner::PlaneView& view(int m, int levels, Make&& make)
    {
        std::lock_guard<std::mutex> lock(m_mutex);
        if (m_views.size() < size_t(levels))
            m_views.resize(size_t(levels));
        if (!m_views[m])
            m_views[m] = make();
        return *m_views[m];
    }

    std::shared_ptr<const gardner::PlaneColumns>
    columns(const gardner::PlaneView& view, int m, int block)
    {
        return get<gardner::PlaneColumns>(m_columns, view, m, block,
                                          view.width());
    }
    std::shared_ptr<const gardner::PlaneRows>
    rows(const gardner::PlaneView& view, int m, int block)
    {
        return get<gardner::PlaneRows>(m_rows, view, m, block, view.height());
    }

    void clear()
    {
        std::lock_guard<std::mutex> lock(m_mutex);
        m_columns.clear();
        m_rows.clear();
        m_order.clear();
        m_bytes = 0;
        m_views.clear();
    }

private:
    using Key = std::pair<int, int>;  ///< level, block
    template<class Table>
    using Map = std::map<Key, std::shared_ptr<const Table>>;

    template<class Table>
    std::shared_ptr<const Table> get(Map<Table>& map,
                                     const gardner::PlaneView& view, int m,
                                     int block, int size)
    {
        const Key key(m, block);
        {
            std::lock_guard<std::mutex> lock(m_mutex);
            auto found = map.find(key);
            if (found != map.end())
                return found->second;
        }
        // Made outside the lock, so threads needing different blocks make
        // them at once; two making the same block make the same bits.
        auto table  = std::make_shared<Table>();
        const int b = block * gardner::PlaneView::kBlock;
        const int e = std::min(size, b + gardner::PlaneView::kBlock);
        if constexpr (std::is_same_v<Table, gardner::PlaneColumns>)
            view.columns(b, e, *table);
        else
            view.rows(b, e, *table);
        std::lock_guard<std::mutex> lock(m_mutex);
        auto inserted = map.emplace(key, table);
        if (!inserted.second)
            return inserted.first->second;
        m_bytes += table->bytes();
        m_order.emplace_back(std::is_same_v<Table, gardner::PlaneColumns>, key);
        while (m_bytes > kMaxBytes && m_order.size() > 1) {
            auto [is_column, old] = m_order.front();
            m_order.pop_front();
            if (is_column) {
                auto it = m_columns.find(old);
                m_bytes -= it->second->bytes();
                m_columns.erase(it);
            } else {
                auto it = m_rows.find(old);
                m_bytes -= it->second->bytes();
                m_rows.erase(it);
            }
        }
        return table;
    }

    std::mutex m_mutex;
    std::vector<std::unique_ptr<gardner::PlaneView>> m_views;
    Map<gardner::PlaneColumns> m_columns;
    Map<gardner::PlaneRows> m_rows;
    std::deque<std::pair<bool, Key>> m_order;  ///< oldest first
    size_t m_bytes = 0;
};

}  // namespace



class GardnerInput final : public ImageInput {
public:
    GardnerInput() { init(); }
    ~GardnerInput() override {}
    const char* format_name() const override { return "gardner"; }
    int supports(string_view feature) const override
    {
        return feature == "procedural";
    }
    bool valid_file(const std::string& filename) const override;
    bool open(const std::string& name, ImageSpec& newspec) override
    {
        return open(name, newspec, ImageSpec());
    }
    bool open(const std::string& name, ImageSpec& newspec,
              const ImageSpec& /*config*/) override;
    bool close() override
    {
        lock_guard lock(*this);
        m_unopened = false;
        init();
        return true;
    }
    const ImageSpec& spec() const override
    {
        serve_unopened();
        return m_spec;
    }
    ImageSpec spec(int subimage, int miplevel) override
    {
        serve_unopened();
        return ImageInput::spec(subimage, miplevel);
    }
    ImageSpec spec_dimensions(int subimage, int miplevel) override
    {
        serve_unopened();
        return ImageInput::spec_dimensions(subimage, miplevel);
    }
    int current_subimage() const override
    {
        serve_unopened();
        return m_subimage;
    }
    int current_miplevel() const override
    {
        serve_unopened();
        return m_miplevel;
    }
    bool seek_subimage(int subimage, int miplevel) override;

    bool read_native_scanline(int subimage, int miplevel, int y, int z,
                              void* data) override
    {
        return read_native_scanlines(subimage, miplevel, y, y + 1, z, 0,
                                     m_topspec.nchannels, data);
    }
    bool read_native_scanlines(int subimage, int miplevel, int ybegin, int yend,
                               int z, void* data) override
    {
        return read_native_scanlines(subimage, miplevel, ybegin, yend, z, 0,
                                     m_topspec.nchannels, data);
    }
    bool read_native_scanlines(int subimage, int miplevel, int ybegin, int yend,
                               int z, int chbegin, int chend,
                               void* data) override;
    bool read_native_tile(int subimage, int miplevel, int x, int y, int z,
                          void* data) override;
    using ImageInput::read_scanlines;
    /// Pixels in the native type, contiguous (read_image()'s and
    /// ImageBuf's usual request) render straight into the host's buffer;
    /// ImageInput's version would render into a scratch buffer and copy.
    bool read_scanlines(int subimage, int miplevel, int ybegin, int yend, int z,
                        int chbegin, int chend, TypeDesc format, void* data,
                        stride_t xstride = AutoStride,
                        stride_t ystride = AutoStride) override;
    bool read_native_tiles(int subimage, int miplevel, int xbegin, int xend,
                           int ybegin, int yend, int zbegin, int zend,
                           void* data) override
    {
        return read_native_tiles(subimage, miplevel, xbegin, xend, ybegin, yend,
                                 zbegin, zend, 0, m_topspec.nchannels, data);
    }
    bool read_native_tiles(int subimage, int miplevel, int xbegin, int xend,
                           int ybegin, int yend, int zbegin, int zend,
                           int chbegin, int chend, void* data) override;

private:
    /// No open() or close() has reached this reader yet.
    std::atomic<bool> m_unopened { true };
    gardner::ImageRequest m_request;                   ///< what the name asks
    std::optional<gardner::GardnerTexture> m_texture;  ///< built from it
    /// The plane view's tables (they refer to *m_texture).
    mutable PlaneTables m_tables;
    double m_T1   = 0;    ///< resolved threshold (eq. 9)
    int m_nlevels = 0;    ///< MIP levels served
    ImageSpec m_topspec;  ///< level 0
    int m_subimage = -1;  ///< current subimage
    int m_miplevel = -1;  ///< current MIP level

    /// Reset everything to the initial state.
    void init()
    {
        m_request = gardner::ImageRequest();
        m_tables.clear();
        m_texture.reset();
        m_T1       = 0;
        m_nlevels  = 0;
        m_topspec  = ImageSpec();
        m_spec     = ImageSpec();
        m_subimage = -1;
        m_miplevel = -1;
    }

    /// ImageInput::open("gardner"), and oiiotool's reading of that name,
    /// return the reader OpenImageIO makes for the format name without
    /// calling open() (a name without an extension is taken for a format
    /// name), so the host would see a 0×0 image or read one.  A reader
    /// used before any open() or close() therefore serves that bare name,
    /// the default texture (gardner_name.h, kFormatName).
    void serve_unopened() const
    {
        if (!m_unopened.load())
            return;
        auto* self = const_cast<GardnerInput*>(this);
        lock_guard lock(*self);
        if (!m_unopened.load())
            return;
        ImageSpec spec;
        self->open(std::string(gardner::kFormatName), spec);
    }

    /// model.md §8: level m is max(1, W>>m) × max(1, H>>m).
    int level_width(int m) const { return std::max(1, m_request.width >> m); }
    int level_height(int m) const { return std::max(1, m_request.height >> m); }

    /// The caller's subimage/level/region/channels are those of this image.
    bool check_read(int subimage, int miplevel, int xbegin, int xend,
                    int ybegin, int yend, int zbegin, int zend, int chbegin,
                    int chend);

    /// Render [xbegin, xend) × [ybegin, yend) of level `m`, channels
    /// [chbegin, chend), in the native type, into `data` with `ystride`
    /// bytes between rows; rows split over the thread pool when large.
    void render_region(int m, int xbegin, int xend, int ybegin, int yend,
                       int chbegin, int chend, char* data,
                       stride_t ystride) const;

    /// The same for a range of rows, on the calling thread, in bands of
    /// at most kBandRows rows so that no step holds the region twice.
    void render_rows(int m, int xbegin, int xend, int ybegin, int yend,
                     int chbegin, int chend, char* data,
                     stride_t ystride) const;
    void render_band(int m, int xbegin, int xend, int ybegin, int yend,
                     int chbegin, int chend, char* data,
                     stride_t ystride) const;
    static constexpr int kBandRows = 32;
};



// Obligatory material to make this a recognizable imageio plugin:
OIIO_PLUGIN_EXPORTS_BEGIN

OIIO_EXPORT int gardner_imageio_version = OIIO_PLUGIN_VERSION;

OIIO_EXPORT const char*
gardner_imageio_library_version()
{
    static const std::string v = std::string("gardner ") + gardner::version();
    return v.c_str();
}

OIIO_EXPORT ImageInput*
gardner_input_imageio_create()
{
    return new GardnerInput;
}

OIIO_EXPORT const char* gardner_input_extensions[] = { "gardner", nullptr };

OIIO_PLUGIN_EXPORTS_END



bool
GardnerInput::valid_file(const std::string& filename) const
{
    // Exactly the names open() serves: the right form and keys that parse.
    // Hosts that probe with valid_file() never call open() on a name it
    // refuses, so this is also where such a name's message is reported.
    if (!gardner::is_gardner_name(filename))
        return false;
    gardner::ImageRequest request;
    gardner::Status s = gardner::parse_gardner_name(filename, request);
    if (!s.ok())
        report_dropped_error(filename, "gardner: " + s.message());
    return s.ok();
}



bool
GardnerInput::open(const std::string& name, ImageSpec& newspec,
                   const ImageSpec& /*config*/)
{
    lock_guard lock(*this);
    m_unopened = false;
    init();
    // -1: no `tile` key; parse_gardner_name() keeps what it is not given.
    m_request.tile_width = m_request.tile_height = -1;
    gardner::Status err = gardner::parse_gardner_name(name, m_request);
    if (err.ok() && m_request.tile_width < 0) {
        // Tiled by default above kMaxUntiledPixels (docs/plugin.md).
        const bool big = int64_t(m_request.width) * m_request.height
                         > kMaxUntiledPixels;
        m_request.tile_width = m_request.tile_height = big ? kDefaultTile : 0;
    }
    if (err.ok()) {
        auto texture = gardner::GardnerTexture::Create(m_request.model.texture);
        if (texture)
            m_texture = std::move(*texture);
        err = texture.status();
    }
    if (!err.ok()) {
        std::string message = "gardner: " + err.message();
        errorfmt("{}", message);
        if (gardner::is_gardner_name(name))
            report_dropped_error(name, message);
        init();
        return false;
    }

    // The fingerprint hashes every resolved key and the version: it changes
    // whenever a pixel could.
    std::vector<gardner::KeyValue> resolved = m_request.resolved();
    std::string canonical = std::string("gardner ") + gardner::version() + "\n";
    for (const auto& kv : resolved)
        canonical += kv.key + "=" + kv.value + "\n";
    std::string sha1 = SHA1::digest(canonical.data(), canonical.size());
    m_T1             = cached_t1(sha1, m_request.model);

    const auto& r = m_request;
    m_nlevels     = 1;
    if (r.mip)
        while (level_width(m_nlevels - 1) > 1
               || level_height(m_nlevels - 1) > 1)
            ++m_nlevels;

    ImageSpec& s = m_topspec;
    s            = ImageSpec(r.width, r.height, int(r.channels.size()),
                             native_type(r.type));
    s.channelnames.clear();
    for (gardner::Channel c : r.channels)
        s.channelnames.emplace_back(gardner::channel_name(c));
    s.alpha_channel = -1;
    for (size_t i = 0; i < r.channels.size(); ++i)
        if (r.channels[i] == gardner::Channel::A)
            s.alpha_channel = int(i);
    if (r.tile_width) {
        s.tile_width  = r.tile_width;
        s.tile_height = r.tile_height;
        s.tile_depth  = 1;
    }
    // "OpenImageIO ...", as maketx and oiiotool -otex write it: ImageCache
    // trusts a texture's oiio:SHA-1 only from a Software of that form (with
    // tiles and a textureformat), and erases it otherwise (OpenImageIO
    // 2.4's check_texture_metadata_sanity()).  With it, two names of one
    // tiled, MIP-mapped texture share one set of tiles (deduplicate).
    s.attribute("Software",
                std::string("OpenImageIO " OIIO_VERSION_STRING " : gardner ")
                    + gardner::version());
    // Writers keep ImageDescription but drop "gardner:" attributes (a
    // format's own prefix), so the description also carries every key.
    std::string description = r.view == gardner::View::Sky
                                  ? "Gardner cloud texture, sky view:"
                                  : "Gardner cloud texture, plane view:";
    for (const auto& kv : resolved)
        description += " " + kv.key + "=" + kv.value;
    s.attribute("ImageDescription", description);
    s.attribute("oiio:SHA-1", sha1);
    for (const auto& kv : resolved)
        add_key_attribute(s, kv);
    // (Attribute names ignore case: "gardner:T1" would replace "gardner:t1".)
    s.attribute("gardner:resolved_t1", TypeDesc::DOUBLE, &m_T1);
    // (gardner:preset, the cloud type, is a resolved key.)
    if (!r.preset_file.empty())
        s.attribute("gardner:preset_file", r.preset_file);
    const bool colour = r.has_channel(gardner::Channel::R)
                        || r.has_channel(gardner::Channel::G)
                        || r.has_channel(gardner::Channel::B);
    if (colour)
        s.attribute("oiio:ColorSpace", "Linear");
    // Only R, G and B are premultiplied by A; T and I are not.  Without
    // colour, say so, or PNG and TIFF writers take T for premultiplied and
    // divide it by A (`channels=T,A` would be stored as min(1, T/A)).
    if (s.alpha_channel >= 0 && !colour)
        s.attribute("oiio:UnassociatedAlpha", 1);
    if (r.mip) {
        s.attribute("textureformat", "Plain Texture");
        s.attribute("wrapmodes",
                    r.tileable ? "periodic,periodic" : "black,black");
    }

    bool ok = seek_subimage(0, 0);
    newspec = m_spec;
    return ok;
}



bool
GardnerInput::seek_subimage(int subimage, int miplevel)
{
    serve_unopened();
    lock_guard lock(*this);
    if (subimage == m_subimage && miplevel == m_miplevel)
        return true;
    if (subimage != 0 || miplevel < 0 || miplevel >= m_nlevels)
        return false;  // one subimage; levels only as far as 1×1
    m_subimage         = subimage;
    m_miplevel         = miplevel;
    m_spec             = m_topspec;
    m_spec.width       = level_width(miplevel);
    m_spec.height      = level_height(miplevel);
    m_spec.full_width  = m_spec.width;
    m_spec.full_height = m_spec.height;
    return true;
}



bool
GardnerInput::check_read(int subimage, int miplevel, int xbegin, int xend,
                         int ybegin, int yend, int zbegin, int zend,
                         int chbegin, int chend)
{
    serve_unopened();
    if (!m_texture) {
        errorfmt("gardner: no image is open");
        return false;
    }
    if (subimage != 0 || miplevel < 0 || miplevel >= m_nlevels) {
        errorfmt("gardner: subimage {} MIP level {} does not exist (one "
                 "subimage, {} levels)",
                 subimage, miplevel, m_nlevels);
        return false;
    }
    if (xbegin < 0 || xend > level_width(miplevel) || xbegin >= xend
        || ybegin < 0 || yend > level_height(miplevel) || ybegin > yend
        || zbegin != 0 || zend != 1 || chbegin < 0
        || chend > m_topspec.nchannels || chbegin >= chend) {
        errorfmt("gardner: region x {}-{} y {}-{} z {}-{} channels {}-{} is "
                 "outside MIP level {} ({}x{}, {} channels)",
                 xbegin, xend, ybegin, yend, zbegin, zend, chbegin, chend,
                 miplevel, level_width(miplevel), level_height(miplevel),
                 m_topspec.nchannels);
        return false;
    }
    return true;
}



bool
GardnerInput::read_native_scanlines(int subimage, int miplevel, int ybegin,
                                    int yend, int z, int chbegin, int chend,
                                    void* data)
{
    lock_guard lock(*this);
    if (!check_read(subimage, miplevel, 0, level_width(miplevel), ybegin, yend,
                    z, z + 1, chbegin, chend))
        return false;
    stride_t ystride = stride_t(level_width(miplevel)) * (chend - chbegin)
                       * m_topspec.format.size();
    render_region(miplevel, 0, level_width(miplevel), ybegin, yend, chbegin,
                  chend, static_cast<char*>(data), ystride);
    return true;
}



bool
GardnerInput::read_scanlines(int subimage, int miplevel, int ybegin, int yend,
                             int z, int chbegin, int chend, TypeDesc format,
                             void* data, stride_t xstride, stride_t ystride)
{
    serve_unopened();
    lock_guard lock(*this);
    const TypeDesc native = m_topspec.format;
    const stride_t pixel  = stride_t(chend - chbegin) * native.size();
    if ((format != TypeUnknown && format != native)
        || (xstride != AutoStride && xstride != pixel) || !data) {
        return ImageInput::read_scanlines(subimage, miplevel, ybegin, yend, z,
                                          chbegin, chend, format, data, xstride,
                                          ystride);
    }
    if (!check_read(subimage, miplevel, 0, level_width(miplevel), ybegin, yend,
                    z, z + 1, chbegin, chend))
        return false;
    if (ystride == AutoStride)
        ystride = pixel * level_width(miplevel);
    render_region(miplevel, 0, level_width(miplevel), ybegin, yend, chbegin,
                  chend, static_cast<char*>(data), ystride);
    return true;
}



bool
GardnerInput::read_native_tile(int subimage, int miplevel, int x, int y, int z,
                               void* data)
{
    lock_guard lock(*this);
    const int tw = m_topspec.tile_width, th = m_topspec.tile_height;
    if (!tw) {
        errorfmt("gardner: the image is not tiled (name it with tile=WxH)");
        return false;
    }
    if (x % tw || y % th) {
        errorfmt("gardner: tile origin {},{} is not a multiple of the tile "
                 "size {}x{}",
                 x, y, tw, th);
        return false;
    }
    int xend = std::min(x + tw, level_width(miplevel));
    int yend = std::min(y + th, level_height(miplevel));
    if (!check_read(subimage, miplevel, x, xend, y, yend, z, z + 1, 0,
                    m_topspec.nchannels))
        return false;
    // A tile is always tile_width × tile_height; beyond the edge it is 0.
    const size_t pixel_bytes = m_topspec.pixel_bytes(true);
    if (xend - x < tw || yend - y < th)
        std::memset(data, 0, pixel_bytes * tw * th);
    render_region(miplevel, x, xend, y, yend, 0, m_topspec.nchannels,
                  static_cast<char*>(data), stride_t(pixel_bytes) * tw);
    return true;
}



bool
GardnerInput::read_native_tiles(int subimage, int miplevel, int xbegin,
                                int xend, int ybegin, int yend, int zbegin,
                                int zend, int chbegin, int chend, void* data)
{
    lock_guard lock(*this);
    if (!m_topspec.tile_width) {
        errorfmt("gardner: the image is not tiled (name it with tile=WxH)");
        return false;
    }
    // The region is contiguous, rows of (xend - xbegin) pixels; it may run
    // past the image edge to the end of its last tiles.
    int xclip = std::min(xend, level_width(miplevel));
    int yclip = std::min(yend, level_height(miplevel));
    if (!check_read(subimage, miplevel, xbegin, xclip, ybegin, yclip, zbegin,
                    zend, chbegin, chend))
        return false;
    const size_t pixel_bytes = size_t(chend - chbegin)
                               * m_topspec.format.size();
    const stride_t ystride = stride_t(pixel_bytes) * (xend - xbegin);
    if (xclip < xend || yclip < yend)
        std::memset(data, 0, size_t(ystride) * (yend - ybegin));
    render_region(miplevel, xbegin, xclip, ybegin, yclip, chbegin, chend,
                  static_cast<char*>(data), ystride);
    return true;
}



void
GardnerInput::render_region(int m, int xbegin, int xend, int ybegin, int yend,
                            int chbegin, int chend, char* data,
                            stride_t ystride) const
{
    int64_t pixels = int64_t(yend - ybegin) * (xend - xbegin);
    if (pixels < 65536 || threads() == 1 || yend - ybegin < 2) {
        render_rows(m, xbegin, xend, ybegin, yend, chbegin, chend, data,
                    ystride);
        return;
    }
    parallel_for_chunked(
        ybegin, yend, 0,
        [&](int64_t y0, int64_t y1) {
            render_rows(m, xbegin, xend, int(y0), int(y1), chbegin, chend,
                        data + (y0 - ybegin) * ystride, ystride);
        },
        paropt(threads(), paropt::SplitDir::Y, 1));
}



void
GardnerInput::render_rows(int m, int xbegin, int xend, int ybegin, int yend,
                          int chbegin, int chend, char* data,
                          stride_t ystride) const
{
    for (int y = ybegin; y < yend; y += kBandRows)
        render_band(m, xbegin, xend, y, std::min(yend, y + kBandRows), chbegin,
                    chend, data + stride_t(y - ybegin) * ystride, ystride);
}



void
GardnerInput::render_band(int m, int xbegin, int xend, int ybegin, int yend,
                          int chbegin, int chend, char* data,
                          stride_t ystride) const
{
    using gardner::Channel;
    const gardner::ImageRequest& r = m_request;
    const int w = xend - xbegin, h = yend - ybegin;
    if (w <= 0 || h <= 0)
        return;
    const bool need_I = r.has_channel(Channel::I) || r.has_channel(Channel::R)
                        || r.has_channel(Channel::G)
                        || r.has_channel(Channel::B);
    const double D = r.model.translucency.d;
    // Scratch for the band: T, TR and I, row-major, kept per thread so that
    // reads do not allocate once a thread has served its largest band.
    thread_local std::vector<float> T, TR, I, row;
    const size_t n = size_t(w) * h;
    if (T.size() < n) {
        T.resize(n);
        TR.resize(n);
    }
    if (need_I && I.size() < n)
        I.resize(n);
    if (r.view == gardner::View::Plane) {
        // The level's view and tables are made once and shared by every
        // band, tile and thread (PlaneTables).
        const gardner::PlaneView& view = m_tables.view(m, m_nlevels, [&] {
            return std::make_unique<gardner::PlaneView>(
                *m_texture, m_T1, D, level_width(m), level_height(m),
                r.resolved_window(), r.model.translucency.aa_widen,
                r.model.translucency.aa_ramp);
        });
        constexpr int B                = gardner::PlaneView::kBlock;
        for (int y0 = ybegin; y0 < yend;) {
            auto rows    = m_tables.rows(view, m, y0 / B);
            const int y1 = std::min(yend, rows->end);
            for (int x0 = xbegin; x0 < xend;) {
                auto cols       = m_tables.columns(view, m, x0 / B);
                const int x1    = std::min(xend, cols->end);
                const size_t at = size_t(y0 - ybegin) * w + (x0 - xbegin);
                view.render(*cols, *rows, x0, x1, y0, y1, T.data() + at,
                            TR.data() + at, 1, w);
                x0 = x1;
            }
            y0 = y1;
        }
        if (need_I) {
            // Looking straight at the plane from below: N = V = (0,0,-1)
            // at every pixel, so I is affine in T (eq. 8).
            const glm::dvec3 N(0.0, 0.0, -1.0);
            double I0 = gardner::shade_surface(r.model.shading, N, N, r.sun, 0);
            double I1 = gardner::shade_surface(r.model.shading, N, N, r.sun, 1);
            for (size_t k = 0; k < n; ++k)
                I[k] = float(I0 + (I1 - I0) * T[k]);
        }
    } else {
        glm::dvec3 forward, up;
        gardner::Camera::orientation(r.sky.heading, r.sky.pitch, r.sky.roll,
                                     forward, up);
        auto camera = gardner::Camera::pinhole(glm::dvec3(0.0, 0.0,
                                                          r.sky.camera_height),
                                               forward, up, r.sky.fov,
                                               level_width(m), level_height(m));
        gardner::SkyView view(*m_texture, m_T1, D, *camera, r.sky.altitude,
                              r.model.shading, r.sun,
                              r.model.translucency.aa_widen,
                              r.model.translucency.aa_ramp);
        view.render(xbegin, xend, ybegin, yend, T.data(), TR.data(),
                    need_I ? I.data() : nullptr, 1, w);
    }

    // Assemble the requested channels, one channel at a time along the row
    // (float goes straight into the caller's buffer), then convert each row
    // to the native type.
    const int nch         = chend - chbegin;
    const glm::dvec3 rgb  = r.model.shading.color * r.sun_color;
    const TypeDesc format = m_topspec.format;
    const bool direct     = format == TypeFloat;
    if (!direct && row.size() < size_t(w) * nch)
        row.resize(size_t(w) * nch);
    for (int j = 0; j < h; ++j) {
        float* out      = direct ? reinterpret_cast<float*>(data + j * ystride)
                                 : row.data();
        const float* t  = T.data() + size_t(j) * w;
        const float* tr = TR.data() + size_t(j) * w;
        const float* in = need_I ? I.data() + size_t(j) * w : nullptr;
        for (int c = 0; c < nch; ++c) {
            float* o = out + c;
            switch (r.channels[chbegin + c]) {
            case Channel::T:
                for (int i = 0; i < w; ++i)
                    o[size_t(i) * nch] = t[i];
                break;
            case Channel::TR:
                for (int i = 0; i < w; ++i)
                    o[size_t(i) * nch] = tr[i];
                break;
            case Channel::A:
                for (int i = 0; i < w; ++i)
                    o[size_t(i) * nch] = 1.0f - tr[i];
                break;
            case Channel::I:
                for (int i = 0; i < w; ++i)
                    o[size_t(i) * nch] = in[i];
                break;
            case Channel::R:
            case Channel::G:
            case Channel::B: {
                const Channel ch = r.channels[chbegin + c];
                const double k   = ch == Channel::R   ? rgb.r
                                   : ch == Channel::G ? rgb.g
                                                      : rgb.b;
                for (int i = 0; i < w; ++i)
                    o[size_t(i) * nch] = float(in[i] * k) * (1.0f - tr[i]);
                break;
            }
            }
        }
        if (!direct)
            convert_pixel_values(TypeFloat, row.data(), format,
                                 data + j * ystride, w * nch);
    }
}

OIIO_PLUGIN_NAMESPACE_END
