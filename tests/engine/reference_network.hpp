// An independent, deliberately plain reference of the pmpd~ / pmpd2d~ / pmpd3d~
// per-sample algorithm, written from docs/pmpd-behaviour.md §step and §float32 only (no
// code shared with plugins/engine): array-of-structs, one loop per phase, pmpd's own list
// layout (one list per binding kind and axis), float32 state, every operation rounded to
// float in pmpd's order, except K * pow(|e|, Pow) which C forms in double and rounds once
// (§float32).
#pragma once

#include <cmath>
#include <vector>

namespace ref {

struct Mass {
    float invM = 0;
    float x[3] = { 0, 0, 0 };
    float v[3] = { 0, 0, 0 };
    float f[3] = { 0, 0, 0 };
    float dEnv = 0;
    float dEnvOffset = 0;
};

struct Link {
    int m1 = 0, m2 = 0;
    float K = 0, D = 0;
    float L0 = 0;    // 2D/3D only
    float Lprev = 0; // 2D/3D only: last length
};

struct NLLink {
    int m1 = 0, m2 = 0;
    float K = 0, D = 0, Pow = 1, L0 = 0, Lmin = -1e6f, Lmax = 1e6f;
    float Lstore = 0; // 1D: last deformation; 2D/3D: last length
};

struct Assignment {
    int port = 0; // inlet or outlet
    int mass = 0;
    float gain = 0;
};

// What the run exercised, so a test can tell it covered the interesting branches.
struct Coverage {
    long clamps = 0;
    long nlInside = 0;
    long nlOutside = 0;
    long dEnvApplied = 0;
};

class Model {
public:
    // nIn is only documentation here: run() reads whatever inlets the bindings name.
    Model(int dim, int /*nIn*/, int nOut, int nLoop): mDim(dim), mNumOut(nOut), mLoop(nLoop) {
        for (int a = 0; a < 3; ++a) {
            mMin[a] = -1e6f;
            mMax[a] = 1e6f;
        }
    }

    int dim() const { return mDim; }
    const std::vector<Mass>& masses() const { return mMasses; }
    const std::vector<Link>& links() const { return mLinks; }
    const std::vector<NLLink>& nlLinks() const { return mNL; }
    const Coverage& coverage() const { return mCoverage; }

    // ---- messages (pmpd semantics; the caller passes valid indices) ----

    void mass(float M, const float* pos, float dEnv) {
        Mass m;
        m.invM = M > 0 ? 1.0f / M : 0.0f;
        for (int a = 0; a < mDim; ++a)
            m.x[a] = pos[a];
        m.dEnv = mDim > 1 ? dEnv : 0.0f;
        mMasses.push_back(m);
    }

    // 1D: no rest length, L0 is ignored. 2D/3D: Lprev starts at the current distance.
    void link(int m1, int m2, float K, float D, float L0) {
        Link l;
        l.m1 = m1;
        l.m2 = m2;
        l.K = K;
        l.D = D;
        if (mDim > 1) {
            l.L0 = L0;
            l.Lprev = distance(m1, m2);
        }
        mLinks.push_back(l);
    }

    void nlLink(int m1, int m2, float K, float D, float Pow, float L0, float Lmin, float Lmax) {
        NLLink l;
        l.m1 = m1;
        l.m2 = m2;
        l.K = K;
        l.D = D;
        l.Pow = Pow;
        l.L0 = L0;
        l.Lmin = Lmin;
        l.Lmax = Lmax;
        if (mDim == 1)
            l.Lstore = (mMasses[static_cast<std::size_t>(m1)].x[0] - mMasses[static_cast<std::size_t>(m2)].x[0]) - L0;
        else
            l.Lstore = distance(m1, m2);
        mNL.push_back(l);
    }

    void inPos(int axis, int inlet, int mass, float gain) { mInPos[axis].push_back({ inlet, mass, gain }); }
    void inForce(int axis, int inlet, int mass, float gain) { mInForce[axis].push_back({ inlet, mass, gain }); }
    void outPos(int axis, int outlet, int mass, float gain) { mOutPos[axis].push_back({ outlet, mass, gain }); }
    void outSpeed(int axis, int outlet, int mass, float gain) { mOutSpeed[axis].push_back({ outlet, mass, gain }); }
    void outSpeedNorm(int outlet, int mass, float gain) { mOutSpeedNorm.push_back({ outlet, mass, gain }); }

    void pos(int axis, int mass, float value) { mMasses[static_cast<std::size_t>(mass)].x[axis] = value; }
    void force(int axis, int mass, float value) { mMasses[static_cast<std::size_t>(mass)].f[axis] += value; }
    void setM(int mass, float M) { mMasses[static_cast<std::size_t>(mass)].invM = M > 0 ? 1.0f / M : 0.0f; }
    void setDEnv(int mass, float d) { mMasses[static_cast<std::size_t>(mass)].dEnv = d; }
    void setDEnvOffset(int mass, float d) { mMasses[static_cast<std::size_t>(mass)].dEnvOffset = d; }
    void setK(int link, float v) { mLinks[static_cast<std::size_t>(link)].K = v; }
    void setD(int link, float v) { mLinks[static_cast<std::size_t>(link)].D = v; }
    void setL(int link, float v) { mLinks[static_cast<std::size_t>(link)].L0 = v; }
    void setLCurrent(int link, float p) {
        Link& l = mLinks[static_cast<std::size_t>(link)];
        l.L0 += p * (l.Lprev - l.L0);
    }
    void setNLK(int i, float K) { mNL[static_cast<std::size_t>(i)].K = K; }
    void setNLKPow(int i, float Pow) { mNL[static_cast<std::size_t>(i)].Pow = Pow; }
    void setNLD(int i, float D) { mNL[static_cast<std::size_t>(i)].D = D; }
    void setNLL(int i, float L0) { mNL[static_cast<std::size_t>(i)].L0 = L0; }
    void setNLLMin(int i, float v) { mNL[static_cast<std::size_t>(i)].Lmin = v; }
    void setNLLMax(int i, float v) { mNL[static_cast<std::size_t>(i)].Lmax = v; }
    // Q-A3: in 1D Lstore is the deformation, so this is not "L0 := current length".
    void setNLLCurrent(int i, float p) {
        NLLink& l = mNL[static_cast<std::size_t>(i)];
        l.L0 += p * (l.Lstore - l.L0);
    }
    void setMin(int axis, float v) { mMin[axis] = v; }
    void setMax(int axis, float v) { mMax[axis] = v; }

    // ---- the per-sample algorithm, docs/pmpd-behaviour.md §step ----

    // in[k][s]: inlet k's sample s. Returns out[o][s].
    std::vector<std::vector<float>> run(const std::vector<std::vector<float>>& in, int nSamples) {
        std::vector<std::vector<float>> out(static_cast<std::size_t>(mNumOut), std::vector<float>(static_cast<std::size_t>(nSamples)));
        for (int s = 0; s < nSamples; ++s) {
            for (int l = 0; l < mLoop; ++l) {
                readInputs(in, s);
                if (mDim == 1) {
                    links1D();
                    nlLinks1D();
                } else {
                    linksND();
                    nlLinksND();
                }
                moveMasses();
            }
            std::vector<float> acc(static_cast<std::size_t>(mNumOut), 0.0f);
            for (int a = 0; a < mDim; ++a)
                for (const Assignment& o : mOutPos[a])
                    acc[std::size_t(o.port)] += mMasses[std::size_t(o.mass)].x[a] * o.gain;
            for (int a = 0; a < mDim; ++a)
                for (const Assignment& o : mOutSpeed[a])
                    acc[std::size_t(o.port)] += mMasses[std::size_t(o.mass)].v[a] * o.gain;
            for (const Assignment& o : mOutSpeedNorm)
                acc[std::size_t(o.port)] += speed(mMasses[std::size_t(o.mass)]) * o.gain;
            for (int o = 0; o < mNumOut; ++o)
                out[static_cast<std::size_t>(o)][static_cast<std::size_t>(s)] = acc[static_cast<std::size_t>(o)];
        }
        return out;
    }

private:
    // 2D: sqrt(dy*dy + dx*dx); 3D: sqrt((dy*dy + dx*dx) + dz*dz); float sum, double sqrt.
    float norm(const float* d) const {
        float q = d[1] * d[1] + d[0] * d[0];
        if (mDim == 3)
            q = q + d[2] * d[2];
        return float(std::sqrt(double(q)));
    }

    float distance(int m1, int m2) const {
        float d[3] = { 0, 0, 0 };
        for (int a = 0; a < mDim; ++a)
            d[a] = mMasses[static_cast<std::size_t>(m2)].x[a] - mMasses[static_cast<std::size_t>(m1)].x[a];
        return norm(d);
    }

    float speed(const Mass& m) const {
        if (mDim == 1)
            return std::fabs(m.v[0]);
        float q = m.v[0] * m.v[0] + m.v[1] * m.v[1];
        if (mDim == 3)
            q = q + m.v[2] * m.v[2];
        return float(std::sqrt(double(q)));
    }

    // sign(e) * K * |e|^Pow: pow in double, the product K * pow in double, rounded once.
    static float springPow(float K, float e, float Pow) {
        double p = std::pow(double(std::fabs(e)), double(Pow));
        float F = float(double(K) * p);
        if (e < 0)
            F = -F;
        return F;
    }

    void readInputs(const std::vector<std::vector<float>>& in, int s) {
        for (int a = 0; a < mDim; ++a)
            for (const Assignment& i : mInPos[a])
                mMasses[std::size_t(i.mass)].x[a] = i.gain * in[std::size_t(i.port)][static_cast<std::size_t>(s)];
        for (int a = 0; a < mDim; ++a)
            for (const Assignment& i : mInForce[a])
                mMasses[std::size_t(i.mass)].f[a] += i.gain * in[std::size_t(i.port)][static_cast<std::size_t>(s)];
    }

    // pmpd~: F = K (x1 - x2) + D (v1 - v2); f1 -= F; f2 += F.
    void links1D() {
        for (const Link& l : mLinks) {
            Mass& m1 = mMasses[std::size_t(l.m1)];
            Mass& m2 = mMasses[std::size_t(l.m2)];
            float F = l.K * (m1.x[0] - m2.x[0]);
            F = F + l.D * (m1.v[0] - m2.v[0]);
            m1.f[0] -= F;
            m2.f[0] += F;
        }
    }

    // pmpd~ NLlink: e = x1 - x2 - L0, strict gate Lmin < e < Lmax on the deformation.
    void nlLinks1D() {
        for (NLLink& l : mNL) {
            Mass& m1 = mMasses[std::size_t(l.m1)];
            Mass& m2 = mMasses[std::size_t(l.m2)];
            float e = m1.x[0] - m2.x[0] - l.L0;
            l.Lstore = e;
            if (l.Lmin < e && e < l.Lmax) {
                ++mCoverage.nlInside;
                float F = springPow(l.K, e, l.Pow);
                F = F + l.D * (m1.v[0] - m2.v[0]);
                m1.f[0] -= F;
                m2.f[0] += F;
            } else {
                ++mCoverage.nlOutside;
            }
        }
    }

    // Applies F along delta = x2 - x1: f1 += (F * delta) / L, f2 -= the same.
    void applyAlong(Mass& m1, Mass& m2, const float* delta, float L, float F) {
        float invL = L != 0 ? 1.0f / L : 0.0f;
        for (int a = 0; a < mDim; ++a) {
            float Fa = (F * delta[a]) * invL;
            m1.f[a] += Fa;
            m2.f[a] -= Fa;
        }
    }

    // pmpd2d~/3d~: F = K (L - L0) + D (L - Lprev), Lprev = L.
    void linksND() {
        for (Link& l : mLinks) {
            Mass& m1 = mMasses[std::size_t(l.m1)];
            Mass& m2 = mMasses[std::size_t(l.m2)];
            float delta[3] = { 0, 0, 0 };
            for (int a = 0; a < mDim; ++a)
                delta[a] = m2.x[a] - m1.x[a];
            float L = norm(delta);
            float F = l.K * (L - l.L0);
            F = F + l.D * (L - l.Lprev);
            l.Lprev = L;
            applyAlong(m1, m2, delta, L, F);
        }
    }

    // pmpd2d~/3d~ NLlink: strict gate Lmin < L < Lmax on the length; Lstore = L always.
    void nlLinksND() {
        for (NLLink& l : mNL) {
            Mass& m1 = mMasses[std::size_t(l.m1)];
            Mass& m2 = mMasses[std::size_t(l.m2)];
            float delta[3] = { 0, 0, 0 };
            for (int a = 0; a < mDim; ++a)
                delta[a] = m2.x[a] - m1.x[a];
            float L = norm(delta);
            if (l.Lmin < L && L < l.Lmax) {
                ++mCoverage.nlInside;
                float F = springPow(l.K, L - l.L0, l.Pow);
                F = F + l.D * (L - l.Lstore);
                l.Lstore = L;
                applyAlong(m1, m2, delta, L, F);
            } else {
                ++mCoverage.nlOutside;
                l.Lstore = L;
            }
        }
    }

    void moveMasses() {
        for (Mass& m : mMasses) {
            if (mDim > 1 && m.dEnv != 0) {
                float q = m.v[0] * m.v[0] + m.v[1] * m.v[1];
                if (mDim == 3)
                    q = q + m.v[2] * m.v[2];
                if (q != 0) {
                    ++mCoverage.dEnvApplied;
                    float sp = float(std::sqrt(double(q)));
                    float Fd = -((sp - m.dEnvOffset) * m.dEnv);
                    float inv = 1.0f / sp;
                    for (int a = 0; a < mDim; ++a)
                        m.f[a] += (Fd * m.v[a]) * inv;
                }
            }
            for (int a = 0; a < mDim; ++a) {
                m.v[a] += m.f[a] * m.invM;
                m.f[a] = 0;
                m.x[a] += m.v[a];
            }
            bool outside = false;
            for (int a = 0; a < mDim; ++a)
                if (m.x[a] < mMin[a] || m.x[a] > mMax[a])
                    outside = true;
            if (outside) {
                ++mCoverage.clamps;
                for (int a = 0; a < mDim; ++a) {
                    float c = m.x[a];
                    if (c < mMin[a])
                        c = mMin[a];
                    if (c > mMax[a])
                        c = mMax[a];
                    m.v[a] -= (m.x[a] - c);
                    m.x[a] = c;
                }
            }
        }
    }

    int mDim, mNumOut, mLoop;
    std::vector<Mass> mMasses;
    std::vector<Link> mLinks;
    std::vector<NLLink> mNL;
    std::vector<Assignment> mInPos[3], mInForce[3], mOutPos[3], mOutSpeed[3], mOutSpeedNorm;
    float mMin[3], mMax[3];
    Coverage mCoverage;
};

} // namespace ref
