// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/cluster.h"

#include "gardner/util/hash.h"
#include "gardner/util/math.h"
#include "gardner/util/text.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace gardner {

namespace {

    constexpr uint64_t kGamma       = 0x9e3779b97f4a7c15ull;
    constexpr uint64_t kClusterSalt = 0x636c7573746572ull;  // "cluster"
    constexpr uint64_t kFieldSalt   = 0x6669656c64ull;      // "field"
    constexpr uint64_t kTextureSalt = 0x74657874757265ull;  // "texture"
    constexpr double kAnvilSpread   = 1.8;  // cluster.h: the anvil's ellipse

    /// scatter_field()'s limits (cluster.h): tries per cluster placed, the
    /// most clusters, a refused overlap (of the smaller radius), and the
    /// mean of a footprint's other axis (0.7-1 of its diameter).
    constexpr double kTriesPerCluster = 50;
    constexpr size_t kMaxClusters     = 100000;
    constexpr double kMaxOverlap      = 0.3;
    constexpr double kMeanAspect      = 0.85;

    /// Value k of a stream is hash_to_unit(mix64(key + k·γ)): SplitMix64's own
    /// sequence, integer arithmetic only, so every platform draws the same.
    class Draws {
    public:
        Draws(uint64_t seed, uint64_t salt)
            : m_key(mix64(seed ^ salt))
        {
        }
        double uniform()
        {
            return hash_to_unit(mix64(m_key + ++m_count * kGamma));
        }
        double uniform(double lo, double hi)
        {
            return lo + (hi - lo) * uniform();
        }

    private:
        uint64_t m_key, m_count = 0;
    };

    /// An ellipsoid in the footprint's frame: centre (u, v, z), u and v along
    /// the footprint's axes, and radii along u, v, z.
    struct Blob {
        glm::dvec3 c, r;
    };

    /// A cluster grown in the footprint's frame, where the footprint is
    /// (u/a)² + (v/b)² <= 1; "normalised" means u/a, v/b.  Every blob's centre
    /// is put inside a blob placed before it, so each overlaps its parent.
    class Builder {
    public:
        explicit Builder(const ClusterShape& s)
            : a(s.footprint.x / 2)
            , b(s.footprint.y / 2)
            , z0(s.base.z)
            , H(s.height)
            , top(s.base.z + s.height)
            , rnd(s.seed, kClusterSalt)
        {
            blobs.reserve(size_t(s.count));
        }

        /// Shrink the horizontal radii so the blob's section lies inside the
        /// footprint's ellipse scaled by `limit`: normalised, the section lies
        /// within max(r.x/a, r.y/b) of the centre.
        Blob fit(Blob o, double limit = 1) const
        {
            double room = limit - std::sqrt(sq(o.c.x / a) + sq(o.c.y / b));
            double s    = std::max(o.r.x / a, o.r.y / b);
            if (s > room)
                o.r *= glm::dvec3(room / s, room / s, 1);
            return o;
        }

        /// The point of `p` a fraction e of the way to its surface, towards
        /// azimuth θ (cycles) and elevation sine `sin_el`: inside p for e < 1.
        glm::dvec3 inside(const Blob& p, double e, double theta,
                          double sin_el = 0) const
        {
            double h = e * std::sqrt(1 - sin_el * sin_el);
            return p.c
                   + glm::dvec3(h * p.r.x * cos2pi(theta),
                                h * p.r.y * sin2pi(theta), e * p.r.z * sin_el);
        }

        /// Horizontal radii s·(a, b), each with a little jitter.
        glm::dvec2 section(double s)
        {
            return { s * a * rnd.uniform(0.85, 1),
                     s * b * rnd.uniform(0.85, 1) };
        }

        static double sq(double x) { return x * x; }

        double a, b, z0, H, top;
        Draws rnd;
        std::vector<Blob> blobs;
    };

    /// p(D) ∝ D^-α on [lo, hi]: F(D) = ((D/lo)^k - 1) / ((hi/lo)^k - 1) with
    /// k = 1 - α, inverted at u; α = 1 is the log form, F = ln(D/lo)/ln(hi/lo).
    double power_law_diameter(double u, double lo, double hi, double alpha)
    {
        double k = 1 - alpha;
        double D
            = std::fabs(k) < 1e-9
                  ? lo * std::pow(hi / lo, u)
                  : lo * std::pow(1 + u * (std::pow(hi / lo, k) - 1), 1 / k);
        return std::clamp(D, lo, hi);  // rounding only
    }

    /// The ellipsoids of a field's cluster of diameter D: density × D / 1000
    /// rounded, in 3..64.
    int cluster_count(const FieldShape& field, double D)
    {
        return int(
            std::clamp(std::floor(field.density * D / 1000 + 0.5), 3.0, 64.0));
    }

    /// The mean area of the disc of radius R about a point uniform over a
    /// W × H rectangle that lies inside it: πR² less what the edges cut
    /// off (exact for R <= min(W, H); R is clamped to that).
    double area_inside(double R, double W, double H)
    {
        R = std::min(R, std::min(W, H));
        return kPi * R * R - 4 * R * R * R * (W + H) / (3 * W * H)
               + R * R * R * R / (2 * W * H);
    }

    std::string pair(const glm::dvec2& v)
    {
        return format_number(v.x) + "," + format_number(v.y);
    }

}  // namespace

Status
validate(const ClusterShape& shape)
{
    const glm::dvec3& o = shape.base;
    const glm::dvec2& f = shape.footprint;
    if (!(std::isfinite(o.x) && std::isfinite(o.y) && std::isfinite(o.z)))
        return Status::error("base: expected three finite numbers, got "
                             + format_vec3(o));
    if (!(f.x > 0 && f.y > 0 && std::isfinite(f.x) && std::isfinite(f.y)))
        return Status::error("footprint: expected two numbers > 0, got "
                             + pair(f));
    if (!(shape.height > 0 && std::isfinite(shape.height)))
        return Status::error("height: expected a number > 0, got "
                             + format_number(shape.height));
    if (shape.count < 1 || shape.count > 4096)
        return Status::error("count: expected an integer in 1..4096, got "
                             + std::to_string(shape.count));
    if (!std::isfinite(shape.heading))
        return Status::error("heading: expected a finite number, got "
                             + format_number(shape.heading));
    return {};
}

std::vector<ClusterEllipsoid>
build_cluster(const ClusterShape& shape)
{
    if (!validate(shape).ok())
        return {};
    Builder B(shape);
    Draws& rnd     = B.rnd;
    auto& blobs    = B.blobs;
    const double H = B.H, z0 = B.z0;
    const int n      = shape.count;
    const bool anvil = shape.anvil && n >= 3;
    // The budget: nb flat base blobs, a tower (a column under an anvil) of
    // m links, na anvil blobs, the rest turrets.
    const int nb = n >= 24 ? 4 : n >= 10 ? 3 : n >= 4 ? 2 : 1;
    const int na = !anvil ? 0 : n >= 40 ? 6 : n >= 10 ? 3 : n >= 6 ? 2 : 1;
    const int m  = std::min(std::clamp(int(0.3 * n + 0.5), 1, anvil ? 6 : 4),
                            n - nb - na);
    if (n == 1)  // one ellipsoid filling the footprint, base to top
        blobs.push_back({ { 0, 0, z0 + H / 2 }, { B.a, B.b, H / 2 } });

    // The anvil is sized first: the column's top must reach its centre.
    // Drawn out along the footprint's x axis (downwind; the heading turns
    // it), 0.7 of that across.
    glm::dvec2 ra = anvil
                        ? B.section(rnd.uniform(1.35, 1.6)) * glm::dvec2(1, 0.7)
                        : glm::dvec2(0);
    double rza    = std::min(0.15 * H, 0.22 * std::min(ra.x, ra.y));

    // Link k of the tower stands on link k-1, centre inside it:
    // z_k = z_{k-1} + f_k·rz_{k-1}, rz_k = q_k·rz_{k-1} (f + q > 1, so the
    // tops rise and the bottoms never sink).  Link 0 stands in base blob 0
    // (half-thickness hb) at z0 + hb·(1 + f_0), so the last top is
    // z0 + T = z0 + hb·(1 + f_0) + rz_0·S with S = Σ f_k·Π q_j + Π q_j.
    std::vector<double> f(size_t(std::max(m, 1))), q(f.size());
    for (size_t k = 0; k < f.size(); ++k) {
        f[k] = anvil ? rnd.uniform(0.65, 0.8) : rnd.uniform(0.55, 0.75);
        q[k] = anvil ? rnd.uniform(0.9, 1.0) : rnd.uniform(0.75, 0.9);
    }
    double S = 0, P = 1;
    for (size_t k = 1; k < size_t(m); ++k) {
        S += f[k] * P;
        P *= q[k];
    }
    S += P;
    // Cumulus: the top near the height; a column: the anvil's centre.
    double T  = anvil ? H - rza : H * rnd.uniform(0.92, 1.0);
    double hb = H * (anvil ? 0.1 : 0.16) * rnd.uniform(0.9, 1.1);
    // rz_0 <= c·hb: link 0 on or above z0 takes c = 1 + f_0; a cumulus
    // takes c = 0.8, every link shallower than the base, its mass low.
    double c   = anvil ? 1 + f[0] : 0.8;
    hb         = std::max(hb, T / ((1 + f[0]) + c * S));
    double rz0 = (T - hb * (1 + f[0])) / S;

    // The flat base: blob 0 near the middle, the rest around it with
    // their centres inside it, all resting on z0.
    if (n > 1) {
        double e0 = 0.1 * rnd.uniform(), t0 = rnd.uniform();
        glm::dvec2 s0 = B.section(rnd.uniform(0.6, 0.7));
        blobs.push_back(
            B.fit({ { e0 * B.a * cos2pi(t0), e0 * B.b * sin2pi(t0), z0 + hb },
                    { s0.x, s0.y, hb } }));
        for (int i = 1; i < nb; ++i) {
            double theta = t0 + double(i - 1) / (nb - 1)
                           + rnd.uniform(-0.08, 0.08);
            Blob o { B.inside(blobs[0], rnd.uniform(0.5, 0.75), theta),
                     glm::dvec3(B.section(rnd.uniform(0.4, 0.55)),
                                hb * rnd.uniform(0.75, 1)) };
            o.c.z = z0 + o.r.z;
            blobs.push_back(B.fit(o));
        }
    }

    // The tower: cumulus links a little wider than tall and narrower than
    // the link below, leaning up to 0.2 of it; a column of a constant
    // width, 0.7-0.85 of the footprint, nearly straight (a cumulonimbus is
    // a broad tower, not a stem under a cap).
    double rz = rz0, z = z0 + hb * (1 + f[0]);
    size_t below = 0;
    for (int k = 0; k < m; ++k) {
        if (k > 0) {
            z += f[size_t(k)] * rz;
            rz *= q[size_t(k)];
        }
        const Blob& p = blobs[below];
        Blob o { B.inside(p, rnd.uniform(0, anvil ? 0.1 : 0.2), rnd.uniform()),
                 {} };
        o.c.z = z;
        if (anvil) {
            o.r = glm::dvec3(B.section(rnd.uniform(0.7, 0.85)), rz);
        } else {
            double w = rz * rnd.uniform(1.1, 1.5);
            o.r      = { std::min(w * rnd.uniform(0.85, 1), 0.9 * p.r.x),
                         std::min(w * rnd.uniform(0.85, 1), 0.9 * p.r.y), rz };
        }
        below = blobs.size();
        blobs.push_back(B.fit(o));
    }

    // Turrets fill a dome over the base, (u/a)² + (v/b)² + (z'/H)³ <= 1
    // (round a column: a cylinder), most of them high.  Each aims at a
    // point of it, pulled into the blob nearest in normalised distance
    // (to 0.8 of the way out: its centre inside), and is smaller the
    // higher it sits; with more turrets each is smaller, as (12/n)^(1/4).
    const double scale = std::sqrt(std::sqrt(12.0 / std::max(n, 12)));
    const double tb    = std::min(2 * hb / H, 0.5);  // above the base
    while (int(blobs.size()) < n - na) {
        double t   = tb + (0.95 - tb) * std::sqrt(rnd.uniform());
        double rho = (anvil ? 0.8 : std::sqrt(1 - t * t * t)) * 0.85
                     * std::sqrt(rnd.uniform());
        double th = rnd.uniform();
        glm::dvec3 x(rho * B.a * cos2pi(th), rho * B.b * sin2pi(th),
                     z0 + t * H);
        size_t near = 0;
        double d    = HUGE_VAL;
        for (size_t i = 0; i < blobs.size(); ++i) {
            glm::dvec3 e = (x - blobs[i].c) / blobs[i].r;
            double di    = std::sqrt(e.x * e.x + e.y * e.y + e.z * e.z);
            if (di < d) {
                d    = di;
                near = i;
            }
        }
        const Blob p = blobs[near];
        if (d > 0.8)
            x = p.c + (x - p.c) * (0.8 / d);
        double s = scale * rnd.uniform(0.22, 0.38)
                   * (1 - 0.55 * (x.z - z0) / H);
        Blob o { x, glm::dvec3(B.section(s), 0) };
        o.r.z = std::max(o.r.x, o.r.y) * rnd.uniform(0.75, 1);
        // Under the top and over the base; lowering the centre towards
        // p's keeps it inside p.
        if (o.c.z > p.c.z)
            o.c.z = std::min(o.c.z, std::max(p.c.z, B.top - o.r.z));
        o.r.z = std::min({ o.r.z, B.top - o.c.z, o.c.z - z0 });
        o     = B.fit(o);
        o.r.z = std::min(o.r.z, 1.3 * std::max(o.r.x, o.r.y));  // no spikes
        blobs.push_back(o);
    }

    // The anvil: flat, over the column's last link (whose top is at its
    // centre), its top at the top; the rest downwind (+x), centres inside
    // it, so that it overhangs one side far more than the other rather than
    // capping the column evenly.
    if (anvil) {
        const glm::dvec3 c = blobs[below].c;
        const Blob main
            = B.fit({ { c.x, c.y, B.top - rza }, { ra.x, ra.y, rza } },
                    kAnvilSpread);
        blobs.push_back(main);
        for (int i = 1; i < na; ++i) {
            Blob o { B.inside(main, rnd.uniform(0.45, 0.75),
                              rnd.uniform(-0.12, 0.12)),
                     { main.r.x * rnd.uniform(0.5, 0.75),
                       main.r.y * rnd.uniform(0.5, 0.75),
                       rza * rnd.uniform(0.6, 0.9) } };
            o.c.z -= rza * rnd.uniform(0, 0.4);
            blobs.push_back(B.fit(o, kAnvilSpread));
        }
    }

    // To the world: turn the footprint's frame by the heading about Z,
    // which keeps every lowest point where it was.
    double ch = cos2pi(shape.heading / 360), sh = sin2pi(shape.heading / 360);
    // Texture rotations from a stream of their own: the shape's draws, and
    // so the ellipsoids, are what they were without them.
    Draws turn(shape.seed, kTextureSalt);
    std::vector<ClusterEllipsoid> out;
    for (const Blob& o : blobs) {
        glm::dvec3 tr;
        for (int k = 0; k < 3; ++k)
            tr[k] = turn.uniform(0, 360);
        out.push_back({ { shape.base.x + ch * o.c.x - sh * o.c.y,
                          shape.base.y + sh * o.c.x + ch * o.c.y, o.c.z },
                        o.r,
                        { 0, 0, shape.heading },
                        tr });
    }
    return out;
}

Status
validate(const FieldShape& field)
{
    const glm::dvec2 &lo = field.min, &hi = field.max;
    const glm::dvec2 size = hi - lo;  // finite: an area to cover
    if (!(std::isfinite(size.x * size.y) && lo.x < hi.x && lo.y < hi.y))
        return Status::error(
            "min/max: expected finite numbers with min < max on x and y, "
            "got min "
            + pair(lo) + " max " + pair(hi));
    // Far out, a cluster's ellipsoids lose their shape to double precision.
    if (!(std::fabs(lo.x) <= kMaxFieldCoordinate
          && std::fabs(lo.y) <= kMaxFieldCoordinate
          && std::fabs(hi.x) <= kMaxFieldCoordinate
          && std::fabs(hi.y) <= kMaxFieldCoordinate))
        return Status::error(
            "min/max: expected coordinates within +-1e9, got min " + pair(lo)
            + " max " + pair(hi));
    if (!std::isfinite(field.base))
        return Status::error("base: expected a finite number, got "
                             + format_number(field.base));
    if (!(field.cover > 0 && field.cover < 1))
        return Status::error("cover: expected a number in (0, 1), got "
                             + format_number(field.cover));
    if (!(field.size_min > 0 && field.size_min <= field.size_max
          && std::isfinite(field.size_max)))
        return Status::error(
            "size_min/size_max: expected 0 < size_min <= size_max, got "
            + format_number(field.size_min) + ", "
            + format_number(field.size_max));
    if (!(field.size_exponent >= -10 && field.size_exponent <= 10))
        return Status::error("size_exponent: expected a number in -10..10, got "
                             + format_number(field.size_exponent));
    if (!(field.aspect > 0 && std::isfinite(field.aspect)))
        return Status::error("aspect: expected a number > 0, got "
                             + format_number(field.aspect));
    if (!(field.density > 0 && std::isfinite(field.density)))
        return Status::error("density: expected a number > 0, got "
                             + format_number(field.density));
    return {};
}

std::vector<ClusterShape>
scatter_field(const FieldShape& field)
{
    std::vector<ClusterShape> out;
    if (!validate(field).ok())
        return out;
    Draws rnd(field.seed, kFieldSalt);
    const uint64_t seeds  = mix64(field.seed + kGamma);
    const glm::dvec2 size = field.max - field.min;
    const double target   = field.cover * size.x * size.y;

    // Footprint circles (radius D/2) in square cells of side at least
    // size_max, so two that can touch are in neighbouring cells, and at
    // most 2^20 cells along a side, so tiny clusters over a wide region do
    // not pile into one clamped cell (a quadratic search).  Keys may
    // collide; that only adds candidates to the exact test.
    const double side = std::max(
        { field.size_max, size.x / 1048576, size.y / 1048576 });
    std::unordered_map<uint64_t, std::vector<size_t>> grid;
    auto index = [&](double x) {  // clamped, to convert to int64
        return uint64_t(int64_t(std::min(std::floor(x / side), 0x1p62)));
    };
    auto cell = [&](glm::dvec2 p, int di, int dj) {
        return (index(p.x - field.min.x) + uint64_t(di)) * kGamma
               + index(p.y - field.min.y) + uint64_t(dj);
    };
    // Refused: overlapping a placed circle by more than 0.3 of the smaller
    // radius.
    auto crowded = [&](glm::dvec2 p, double r) {
        for (int di = -1; di <= 1; ++di)
            for (int dj = -1; dj <= 1; ++dj) {
                auto it = grid.find(cell(p, di, dj));
                if (it == grid.end())
                    continue;
                for (size_t i : it->second) {
                    glm::dvec2 d = p - glm::dvec2(out[i].base);
                    double ri    = out[i].footprint.x / 2;
                    if (r + ri - std::sqrt(d.x * d.x + d.y * d.y)
                        > kMaxOverlap * std::min(r, ri))
                        return true;
                }
            }
        return false;
    };

    // Until the cover is reached, 50 tries per cluster placed run out, or
    // 100000 clusters stand.
    double area = 0, tries = 0;
    while (area < target && tries++ < kTriesPerCluster * double(out.size() + 1)
           && out.size() < kMaxClusters) {
        glm::dvec2 p = field.min
                       + size * glm::dvec2(rnd.uniform(), rnd.uniform());
        double D      = power_law_diameter(rnd.uniform(), field.size_min,
                                           field.size_max, field.size_exponent);
        double aspect = rnd.uniform(0.7, 1.0), heading = rnd.uniform(0, 180);
        double height = field.aspect * D * rnd.uniform(0.85, 1.15);
        if (crowded(p, D / 2))
            continue;
        ClusterShape c;
        c.base      = { p.x, p.y, field.base };
        c.footprint = { D, aspect * D };
        c.height    = height;
        c.count     = cluster_count(field, D);
        c.seed      = mix64(seeds + out.size() * kGamma);
        c.heading   = heading;
        c.anvil     = field.anvil;
        grid[cell(p, 0, 0)].push_back(out.size());
        out.push_back(c);
        area += kPi / 4 * c.footprint.x * c.footprint.y;
    }
    return out;
}

double
estimate_field_ellipsoids(const FieldShape& field)
{
    if (!validate(field).ok())
        return 0;
    const glm::dvec2 size = field.max - field.min;
    const double W = size.x, H = size.y, target = field.cover * W * H;
    // Bin k: the diameter at the middle of its probability, its footprint's
    // mean area and its count per cluster.
    constexpr int K = 32;
    double D[K], area[K], count[K], placed[K] = {};
    for (int k = 0; k < K; ++k) {
        D[k] = power_law_diameter((k + 0.5) / K, field.size_min, field.size_max,
                                  field.size_exponent);
        area[k]  = kPi / 4 * kMeanAspect * D[k] * D[k];
        count[k] = cluster_count(field, D[k]);
    }
    // A candidate of bin k is refused when a placed centre of bin j lies
    // within r_k + r_j - 0.3·min(r_k, r_j): the mean fraction of the region
    // that excludes it, per placed cluster of bin j.
    double exclusion[K][K];
    for (int k = 0; k < K; ++k)
        for (int j = 0; j < K; ++j) {
            double rk = D[k] / 2, rj = D[j] / 2;
            double R        = rk + rj - kMaxOverlap * std::min(rk, rj);
            exclusion[k][j] = area_inside(R, W, H) / (W * H);
        }
    // Candidates in batches of 2 % of the clusters placed, each accepted
    // with probability exp(-Σ_j placed_j·exclusion_kj) (Poisson centres).
    double covered = 0, clusters = 0, tries = 0;
    while (covered < target && tries < kTriesPerCluster * (clusters + 1)
           && clusters < double(kMaxClusters)) {
        const double batch = std::max(1.0, 0.02 * (clusters + 1));
        double accepted[K];
        for (int k = 0; k < K; ++k) {
            double e = 0;
            for (int j = 0; j < K; ++j)
                e += placed[j] * exclusion[k][j];
            accepted[k] = batch / K * std::exp(-e);
        }
        for (int k = 0; k < K; ++k) {
            placed[k] += accepted[k];
            clusters += accepted[k];
            covered += accepted[k] * area[k];
        }
        tries += batch;
    }
    double total = 0;
    for (int k = 0; k < K; ++k)
        total += placed[k] * count[k];
    return total;
}

}  // namespace gardner
