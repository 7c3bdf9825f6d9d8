// MSS engine: interactors, pmpd's force fields acting on a set of masses
// (docs/pmpd-behaviour.md §interactors): ambient force, noise and viscosity; circle,
// line and segment (2D); sphere, plane and cylinder (3D); a force field read from tables
// (iMatrix). One function per kind computes the force on one mass from its position and
// velocity; Network<Dim, Real> applies it to every mass of the interactor, every step
// (persistent interactors, parameters live) or once (the one-shot commands). The state type Real (float or double) is the network's.
#pragma once

#include "mss_laws.hpp"

#include <cmath>
#include <cstdint>

namespace mss {

enum class InterKind : int {
    Ambient = 0, // p: F[3], Rnd[3], D, box min[3], box max[3]
    Circle,      // 2D: cx cy R K p Kt pt Rmin Rmax (pmpd2d iCircle)
    Line,        // 2D: x1 y1 x2 y2 K p Pmin Pmax (pmpd2d iLine)
    Segment,     // 2D: x1 y1 x2 y2 Pmax FN KN DN DT (pmpd iSeg2D)
    Sphere,      // 3D: cx cy cz R K p Rmin Rmax (pmpd3d iSphere)
    Plane,       // 3D: nx ny nz px py pz K p Pmin Pmax (pmpd3d iPlane)
    Cylinder,    // 3D: ax ay az cx cy cz R K p Kt pt Rmin Rmax (pmpd3d iCylinder)
    Matrix,      // 2D: K Xmin Xmax Ymin Ymax nx ny, tables X (and Y) (pmpd2d iMatrix)
    Count
};

constexpr int kInterParams = 16;

struct Interactor {
    std::int32_t kind;
    std::int32_t first, count; // masses: pool[first .. first + count), count < 0: all masses
    std::int32_t tableX, tableY; // Matrix: table indices (tableY < 0: gradient of tableX)
    float p[kInterParams];
};

// What one interactor sees of one mass.
template <typename R> struct MassView {
    R x[3];
    R v[3];
};

namespace inter {

template <typename R> R P(R z, float p) { return law::power(1.f, z, p); }
inline float orOne(float p) { return p == 0.f ? 1.f : p; } // pmpd: p = 0 means 1

template <typename R, typename S> R dot(const R* a, const S* b, int dim) {
    R s = 0;
    for (int k = 0; k < dim; ++k)
        s += a[k] * b[k];
    return s;
}

// Uniform in [-1, 1): a small LCG, so renders are deterministic.
inline float noise(std::uint32_t& state) {
    state = state * 1664525u + 1013904223u;
    return float(state >> 8) * (2.f / 16777216.f) - 1.f;
}

template <int Dim, typename R> void ambient(const Interactor& it, const MassView<R>& m, R* f, std::uint32_t& rng) {
    const float* q = it.p;
    for (int k = 0; k < Dim; ++k)
        if (!(m.x[k] > q[7 + k] && m.x[k] < q[10 + k]))
            return; // outside the open box
    for (int k = 0; k < Dim; ++k)
        f[k] += q[k] + noise(rng) * q[3 + k] - q[6] * m.v[k];
}

template <typename R> void circle(const Interactor& it, const MassView<R>& m, R* f) {
    const float* q = it.p;
    R dx = m.x[0] - q[0], dy = m.x[1] - q[1];
    R r = std::sqrt(dx * dx + dy * dy);
    R d = r - q[2];
    if (!(q[7] < d && d <= q[8]))
        return;
    R nx = r != 0 ? dx / r : 0, ny = r != 0 ? dy / r : 0;
    R pd = P(d, q[4]); // the tangential term uses p too (pmpd: pt is parsed, unused)
    f[0] += -pd * q[3] * nx + (-pd * q[5]) * -ny;
    f[1] += -pd * q[3] * ny + (-pd * q[5]) * nx;
}

template <typename R> void line(const Interactor& it, const MassView<R>& m, R* f) {
    const float* q = it.p;
    R nx = q[3] - q[1], ny = q[0] - q[2];
    R l = std::sqrt(nx * nx + ny * ny);
    if (l == 0) {
        nx = 1;
        ny = 0;
    } else {
        nx /= l;
        ny /= l;
    }
    R d = nx * m.x[0] + ny * m.x[1] - (nx * q[0] + ny * q[1]);
    if (!(q[6] < d && d <= q[7]))
        return;
    R F = -P(d, orOne(q[5])) * q[4];
    f[0] += F * nx;
    f[1] += F * ny;
}

// pmpd's iSeg2D: normal n = (y1 - y2, x2 - x1)/|.|, depth = n.(x - p1), acting while
// -Pmax < depth < 0 and the mass projects between the endpoints.
template <typename R> void segment(const Interactor& it, const MassView<R>& m, R* f) {
    const float* q = it.p;
    R ex = q[2] - q[0], ey = q[3] - q[1];
    R l2 = ex * ex + ey * ey;
    if (l2 == 0)
        return;
    R l = std::sqrt(l2);
    R nx = -ey / l, ny = ex / l; // (y1 - y2, x2 - x1) / l
    R tx = -ny, ty = nx;
    R rx = m.x[0] - q[0], ry = m.x[1] - q[1];
    R depth = nx * rx + ny * ry;
    R along = (rx * ex + ry * ey) / l2;
    if (!(-q[4] < depth && depth < 0 && along >= 0 && along <= 1))
        return;
    R vn = nx * m.v[0] + ny * m.v[1], vt = tx * m.v[0] + ty * m.v[1];
    R Fn = q[5] - q[6] * depth - q[7] * vn;
    R Ft = -q[8] * vt;
    f[0] += Fn * nx + Ft * tx;
    f[1] += Fn * ny + Ft * ty;
}

template <typename R> void sphere(const Interactor& it, const MassView<R>& m, R* f) {
    const float* q = it.p;
    R d[3] = { m.x[0] - q[0], m.x[1] - q[1], m.x[2] - q[2] };
    R r = std::sqrt(dot(d, d, 3));
    if (!(q[6] < r && r <= q[7]) || r == 0)
        return;
    R F = P(q[4] * (q[3] - r), orOne(q[5]));
    for (int k = 0; k < 3; ++k)
        f[k] += F * d[k] / r;
}

template <typename R> void plane(const Interactor& it, const MassView<R>& m, R* f) {
    const float* q = it.p;
    R n[3] = { q[0], q[1], q[2] };
    R l = std::sqrt(dot(n, n, 3));
    if (l == 0) {
        n[0] = 1;
        n[1] = n[2] = 0;
    } else {
        for (R& c : n)
            c /= l;
    }
    R depth = dot(n, m.x, 3) - dot(n, q + 3, 3);
    if (!(q[8] < depth && depth <= q[9]))
        return;
    R F = q[6] * P(-depth, orOne(q[7]));
    for (int k = 0; k < 3; ++k)
        f[k] += F * n[k];
}

template <typename R> void cylinder(const Interactor& it, const MassView<R>& m, R* f) {
    const float* q = it.p;
    R a[3] = { q[0], q[1], q[2] };
    R la = std::sqrt(dot(a, a, 3));
    if (la == 0)
        return;
    for (R& c : a)
        c /= la;
    R rel[3] = { m.x[0] - q[3], m.x[1] - q[4], m.x[2] - q[5] };
    R along = dot(a, rel, 3);
    R b[3] = { rel[0] - along * a[0], rel[1] - along * a[1], rel[2] - along * a[2] };
    R r = std::sqrt(dot(b, b, 3));
    if (!(q[11] < r && r <= q[12]) || r == 0)
        return;
    R n[3] = { b[0] / r, b[1] / r, b[2] / r };
    R t[3] = { a[1] * n[2] - a[2] * n[1], a[2] * n[0] - a[0] * n[2], a[0] * n[1] - a[1] * n[0] };
    R Fn = P(q[7] * (q[6] - r), orOne(q[8]));
    R Ft = P(q[9] * (q[6] - r), orOne(q[10]));
    for (int k = 0; k < 3; ++k)
        f[k] += Fn * n[k] + Ft * t[k];
}

// pmpd2d's iMatrix: the rectangle [Xmin, Xmax) x [Ymin, Ymax) holds an nx x ny grid of
// table values (row-major in x). Two tables: a force field, bilinear, times K. One: the
// gradient-like force K (t[i] - t[i+1], t[i] - t[i+nx]) of the cell's corner values.
template <typename R> void matrix(const Interactor& it, const Table* tables, const MassView<R>& m, R* f) {
    const float* q = it.p;
    const int nx = q[5] >= 2.f ? int(q[5]) : 2, ny = q[6] >= 2.f ? int(q[6]) : 2;
    if (it.tableX < 0)
        return;
    const Table& tx = tables[it.tableX];
    if (!tx.data || tx.size < nx * ny)
        return;
    if (!(m.x[0] >= q[1] && m.x[0] < q[2] && m.x[1] >= q[3] && m.x[1] < q[4]))
        return;
    R gx = (m.x[0] - q[1]) / (q[2] - q[1]) * R(nx - 1);
    R gy = (m.x[1] - q[3]) / (q[4] - q[3]) * R(ny - 1);
    int i = int(gx), j = int(gy);
    if (i > nx - 2)
        i = nx - 2;
    if (j > ny - 2)
        j = ny - 2;
    const R fx = gx - R(i), fy = gy - R(j);
    auto at = [](const Table& t, int k) { return t.data[k * t.stride]; };
    const int c = j * nx + i;
    if (it.tableY >= 0) {
        const Table& ty = tables[it.tableY];
        if (!ty.data || ty.size < nx * ny)
            return;
        auto bilinear = [&](const Table& t) {
            R a = at(t, c) + fx * (at(t, c + 1) - at(t, c));
            R b = at(t, c + nx) + fx * (at(t, c + nx + 1) - at(t, c + nx));
            return a + fy * (b - a);
        };
        f[0] += q[0] * bilinear(tx);
        f[1] += q[0] * bilinear(ty);
        return;
    }
    f[0] += q[0] * (at(tx, c) - at(tx, c + 1));
    f[1] += q[0] * (at(tx, c) - at(tx, c + nx));
}

// The force of interactor `it` on one mass, added to f (Dim components).
template <int Dim, typename R>
void force(const Interactor& it, const Table* tables, const MassView<R>& m, R* f, std::uint32_t& rng) {
    switch (InterKind(it.kind)) {
    case InterKind::Ambient: ambient<Dim>(it, m, f, rng); break;
    case InterKind::Circle: if (Dim == 2) circle(it, m, f); break;
    case InterKind::Line: if (Dim == 2) line(it, m, f); break;
    case InterKind::Segment: if (Dim == 2) segment(it, m, f); break;
    case InterKind::Sphere: if (Dim == 3) sphere(it, m, f); break;
    case InterKind::Plane: if (Dim == 3) plane(it, m, f); break;
    case InterKind::Cylinder: if (Dim == 3) cylinder(it, m, f); break;
    case InterKind::Matrix: if (Dim == 2) matrix(it, tables, m, f); break;
    default: break;
    }
}

// Which kinds a Dim-D model has.
inline bool existsIn(InterKind k, int dim) {
    switch (k) {
    case InterKind::Ambient: return true;
    case InterKind::Circle:
    case InterKind::Line:
    case InterKind::Segment:
    case InterKind::Matrix: return dim == 2;
    default: return dim == 3;
    }
}

} // namespace inter
} // namespace mss
