// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// The packet kernel of texture_packet.cpp, included there once per
// instruction set inside `#pragma GCC target`, each time in its own
// namespace.  Every operation is one IEEE operation per lane, in the order
// of the plain path (texture.cpp) and without contraction, so that every
// build gives every lane the bits of the plain path's arithmetic.

// GARDNER_VECTOR_BYTES: a packet of eight samples takes 8·8/width registers.
#include "vector_ops.inc"

/// reduce_cycles() of util/math.h, lane by lane.
GARDNER_VINLINE vd
reduce_cycles_v(vd t)
{
    const vd round = splat(6755399441055744.0);  // 1.5·2⁵²
    vd n           = (t + round) - round;
    return t - n;
}

/// sin2pi_reduced() of util/math.h, lane by lane: the same fold and the
/// same polynomial.
GARDNER_VINLINE vd
sin2pi_reduced_v(vd r)
{
    vd half = (vd)(((vm)r & (long long)0x8000000000000000ULL)
                   | (vm)splat(0.5));  // copysign(0.5, r)
    vd u    = vabs(r) > 0.25 ? half - r : r;
    vd x    = kTwoPi * u;
    vd x2   = x * x;
    vd p    = splat(-7.6471637318198164759e-13);
    p       = p * x2 + 1.6059043836821614599e-10;
    p       = p * x2 - 2.5052108385441718775e-8;
    p       = p * x2 + 2.7557319223985890653e-6;
    p       = p * x2 - 1.9841269841269841270e-4;
    p       = p * x2 + 8.3333333333333333333e-3;
    p       = p * x2 - 1.6666666666666666667e-1;
    return x + x * x2 * p;
}

/// sin2pi() of util/math.h.
GARDNER_VINLINE vd
sin2pi_v(vd t)
{
    return sin2pi_reduced_v(reduce_cycles_v(t));
}

/// sin(u)/u for the weights, with sinc()'s limit 1 below |u| = 1e-8.  The
/// sine is the same fold as sin2pi_reduced() with the Taylor series to
/// θ²¹ (truncation below 2e-18 on [-π/2, π/2]); its argument is reduced in
/// cycles, whose error grows with |u| as the sine's does but not the
/// quotient's, so the sinc is within a few ulp of std::sin(u)/u at any u.
GARDNER_VINLINE vd
sinc_v(vd u)
{
    constexpr double kInvTwoPi = 1.0 / kTwoPi;
    vd r                       = reduce_cycles_v(u * kInvTwoPi);
    vd half = (vd)(((vm)r & (long long)0x8000000000000000ULL) | (vm)splat(0.5));
    vd f    = vabs(r) > 0.25 ? half - r : r;
    vd x    = kTwoPi * f;
    vd x2   = x * x;
    vd p    = splat(-1.9572941063391263e-20);
    p       = p * x2 + 8.22063524662433e-18;
    p       = p * x2 - 2.8114572543455206e-15;
    p       = p * x2 + 7.647163731819816e-13;
    p       = p * x2 - 1.6059043836821613e-10;
    p       = p * x2 + 2.505210838544172e-08;
    p       = p * x2 - 2.7557319223985893e-06;
    p       = p * x2 + 0.0001984126984126984;
    p       = p * x2 - 0.008333333333333333;
    p       = p * x2 + 0.16666666666666666;
    vd s    = x - x * x2 * p;
    return vabs(u) < 1e-8 ? splat(1.0) : s / u;
}

/// sin(u)/u for |u| < π, where the box weights of `aa_cutoff` <= 1 take
/// it: its Taylor series in u² to u²⁶ (truncation below 1e-15 at π),
/// with no division and its limit 1 at 0 exact; within a few ulp of
/// std::sin(u)/u.
GARDNER_VINLINE vd
sinc_small_v(vd u)
{
    vd s = u * u;
    vd p = splat(-9.183689863795546e-29);
    p    = p * s + 6.446950284384474e-26;
    p    = p * s - 3.868170170630684e-23;
    p    = p * s + 1.9572941063391263e-20;
    p    = p * s - 8.22063524662433e-18;
    p    = p * s + 2.8114572543455206e-15;
    p    = p * s - 7.647163731819816e-13;
    p    = p * s + 1.6059043836821613e-10;
    p    = p * s - 2.505210838544172e-08;
    p    = p * s + 2.7557319223985893e-06;
    p    = p * s - 0.0001984126984126984;
    p    = p * s + 0.008333333333333333;
    p    = p * s - 0.16666666666666666;
    return p * s + 1.0;
}

/// The weight of texture.cpp's weight(mode, q, k, fp) for a frequency whose
/// pixel-space components are (wu, wv), and whether the plain path's weight
/// is nonzero (`box`: exactly where ρ is below the cutoff, since its sinc
/// is never 0 there).
GARDNER_VINLINE vd
weight_v(const PacketModel& m, vd wu, vd wv, vm& nonzero)
{
    vd au = vabs(wu), av = vabs(wv);
    vd rho = au < av ? av : au;  // std::max(|ω_u|, |ω_v|)
    vd w;
    switch (m.mode) {
    case AAMode::None: nonzero = vm {} - 1; return splat(1.0);
    case AAMode::Truncate:
        w       = rho <= m.q_pi ? splat(1.0) : splat(0.0);
        nonzero = w != 0.0;
        return w;
    case AAMode::Fade: {
        // 1 - smoothstep(qπ, 2qπ, ρ), as util/math.h writes it.
        vd t    = (rho - m.q_pi) / (m.two_q_pi - m.q_pi);
        t       = t < 0.0 ? splat(0.0) : (t > 1.0 ? splat(1.0) : t);
        w       = 1.0 - t * t * (3.0 - 2.0 * t);
        nonzero = w != 0.0;
        return w;
    }
    case AAMode::Box:
    default:
        nonzero = rho < m.cut;
        if (m.small_cut)
            w = sinc_small_v(wu * 0.5) * sinc_small_v(wv * 0.5);
        else
            w = sinc_v(wu * 0.5) * sinc_v(wv * 0.5);
        return nonzero ? w : splat(0.0);
    }
}

/// filtered_term() of texture.cpp in 2-D, where m2 = 0 and g2 = 1: the
/// products with g2 and the sums with m2 leave every value as it is (a
/// zero's sign aside, which no sum of the series keeps).
GARDNER_VINLINE vd
filtered_term_2d(vd a, vd m1, vd g1, double j1)
{
    vd v = g1 * sin2pi_v(a + m1);
    return g1 < 1.0 ? v + (1.0 - g1) * j1 * sin2pi_v(a) : v;
}

/// filtered_term() of texture.cpp, its branches as selections.
GARDNER_VINLINE vd
filtered_term_3d(vd a, vd m1, vd g1, double j1, vd m2, vd g2, double j2)
{
    vd v  = g1 * g2 * sin2pi_v(a + m1 + m2);
    vm c1 = g1 < 1.0, c2 = g2 < 1.0;
    v = c1 ? v + (1.0 - g1) * g2 * j1 * sin2pi_v(a + m2) : v;
    v = c2 ? v + g1 * (1.0 - g2) * j2 * sin2pi_v(a + m1) : v;
    v = (c1 & c2) ? v + (1.0 - g1) * (1.0 - g2) * j1 * j2 * sin2pi_v(a) : v;
    return v;
}

/// filtered_packet() for the lanes [c, c + kVectorLanes) of a packet.
GARDNER_VINLINE void
filtered_lanes(const PacketModel& m, const PacketIn& in, int c, double* T_out,
               double* removed_out)
{
    constexpr double kInvTwoPi    = 1.0 / kTwoPi;
    const GardnerTexture::Term* t = m.terms;
    const vd x = load(in.x + c), y = load(in.y + c), z = load(in.z + c);
    const vd ax = load(in.ax + c), ay = load(in.ay + c), az = load(in.az + c);
    const vd bx = load(in.bx + c), by = load(in.by + c), bz = load(in.bz + c);
    const vd zero = splat(0.0), one = splat(1.0);
    vd Sx = zero, Sy = zero;
    vd Vx = zero, Vy = zero, Rx = zero, Ry = zero;
    const double sj = 1 - m.J0 * m.J0, sjz = 1 - m.J0z * m.J0z;
    vm alive_x = vm {} - 1, alive_y = alive_x;  // every lane
    vd wcx_prev = zero, wcy_prev = zero;
    int i = 0;
    for (; i < m.n && any(alive_x | alive_y); ++i) {
        const double FX = kTwoPi * t[i].fx, FY = kTwoPi * t[i].fy;
        vm nz_cx, nz_cy, nz;
        // model.md §5.2: the carriers' weights and their modulations'.  A
        // modulation's frequency FY_i/2 that is term i-1's FY (lacunarity
        // 2) has the weight already computed for term i-1's carrier.
        vd wcx   = weight_v(m, FX * ax, FX * bx, nz_cx);
        vd wcy   = weight_v(m, FY * ay, FY * by, nz_cy);
        vd gx    = m.half_is_prev_y[i]
                       ? wcy_prev
                       : weight_v(m, (FY / 2) * ay, (FY / 2) * by, nz);
        vd gy    = m.half_is_prev_x[i]
                       ? wcx_prev
                       : weight_v(m, (FX / 2) * ax, (FX / 2) * bx, nz);
        wcx_prev = wcx;
        wcy_prev = wcy;
        alive_x &= nz_cx;
        alive_y &= nz_cy;
        vd gz = one, mz = zero;
        if (m.three_d) {
            gz = weight_v(m, (FX / 2) * az, (FX / 2) * bz, nz);
            // eq. 7's modulation, shared by both series.
            mz = m.zphase * sin2pi_v(t[i].fx * (0.5 * z)) * kInvTwoPi;
        }
        // eq. 6: PX_i and PY_i, in cycles.
        vd mx = m.phase * sin2pi_v(t[i].fy * (0.5 * y) + t[i].phiy) * kInvTwoPi;
        vd my = m.phase * sin2pi_v(t[i].fx * (0.5 * x) + t[i].phix) * kInvTwoPi;
        vd cx = t[i].fx * x + t[i].psix;  // the carriers, A of texture.h
        vd cy = t[i].fy * y + t[i].psiy;
        vd vx, vy;
        if (m.three_d) {
            vx = filtered_term_3d(cx, mx, gx, m.J0, mz, gz, m.J0z);
            vy = filtered_term_3d(cy, my, gy, m.J0, mz, gz, m.J0z);
        } else {
            vx = filtered_term_2d(cx, mx, gx, m.J0);
            vy = filtered_term_2d(cy, my, gy, m.J0);
        }
        Sx = alive_x ? Sx + wcx * t[i].C * vx : Sx;
        Sy = alive_y ? Sy + wcy * t[i].C * vy : Sy;
        if (removed_out) {
            // removed_variance_of(): the kept fractions of C_i²/2.
            // In 2-D the plain path's factor ez is 1, which changes no bit.
            vd ex = wcx * wcx, ey = wcy * wcy;
            if (m.three_d) {
                vd ez = 1.0 - (1.0 - gz * gz) * sjz;
                ex    = ex * ez;
                ey    = ey * ez;
            }
            vd kx     = alive_x ? ex * (1.0 - (1.0 - gx * gx) * sj) : zero;
            vd ky     = alive_y ? ey * (1.0 - (1.0 - gy * gy) * sj) : zero;
            double c2 = t[i].C * t[i].C / 2;
            Vx += c2 * kx;
            Vy += c2 * ky;
            Rx += c2 * (1.0 - kx);
            Ry += c2 * (1.0 - ky);
        }
    }
    vd T = m.K * (Sx + m.T0) * (Sy + m.T0);  // eq. 3
    T    = T < 0.0 ? zero : (T > 1.0 ? one : T);
    store(T_out + c, T);
    if (removed_out) {
        // The terms past every lane's last kept one keep nothing.
        for (; i < m.n; ++i) {
            double c2 = t[i].C * t[i].C / 2;
            Vx += c2 * zero;
            Vy += c2 * zero;
            Rx += c2 * (1.0 - zero);
            Ry += c2 * (1.0 - zero);
        }
        double T02 = m.T0 * m.T0;
        vd R       = m.K * m.K * ((T02 + Vy) * Rx + (T02 + Vx) * Ry + Rx * Ry);
        store(removed_out + c, R);
    }
}

/// One packet under `aa_phase=filter`: filter_weights(), eval_filtered() and
/// removed_variance_of() of texture.cpp for its eight lanes, a register's
/// worth at a time.
void
filtered_packet(const PacketModel& m, const PacketIn& in, double* T_out,
                double* removed_out)
{
    for (int c = 0; c < 8; c += kVectorLanes)
        filtered_lanes(m, in, c, T_out, removed_out);
}
