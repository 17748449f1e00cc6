#!/usr/bin/env python3
"""How the constants of drape's `spring_law::inv_sqrt` were chosen.

1/sqrt(x) is a guess from the exponent bits, y0 = bits(R - bits(x) >> 1),
then two steps y <- y * fma(-(b * x) * y, y, a), all in f32 exactly as the
Rust code evaluates them (the fused multiply-add rounds once: here computed
exactly in float64, where the product of two f32 and its sum with a fit,
then rounded to f32). The guess and the steps scale exactly by powers of
4, so every float in [1, 4) is every case of the normal range. For each
magic number R of a short list, a Nelder-Mead search picks (a1, b1) of the
first step that minimise the largest relative error (on every 64th float);
then (a2, b2) of the second, refined one unit in the last place at a time
on all 2^24 floats.

Prints the constants as f32 literals and their errors; takes a few
minutes and needs numpy (`pip install numpy`). Three plain Newton steps
(a = 3/2, b = 1/2) are printed for comparison.
"""
import numpy as np

f32 = np.float32
bits = np.arange(0x3F800000, 0x40800000, dtype=np.uint32)  # every float in [1, 4)
x = bits.view(np.float32)
truth = 1.0 / np.sqrt(x.astype(np.float64))
SUB = slice(None, None, 64)


def guess(r, b=bits):
    return (np.uint32(r) - (b >> np.uint32(1))).view(np.float32)


def step(y, x, a, b):
    t = (f32(b) * x) * y
    fused = (np.float64(f32(a)) - t.astype(np.float64) * y.astype(np.float64)).astype(np.float32)
    return y * fused


def worst(y, t):
    return float(np.max(np.abs(y.astype(np.float64) / t - 1.0)))


def nelder_mead(f, x0, scale, iters=300):
    pts = [np.array(x0, float)] + [np.array(x0, float) + np.eye(len(x0))[i] * scale[i] for i in range(len(x0))]
    vals = [f(p) for p in pts]
    for _ in range(iters):
        order = np.argsort(vals)
        pts, vals = [pts[i] for i in order], [vals[i] for i in order]
        c = np.mean(pts[:-1], axis=0)
        r = c + (c - pts[-1])
        fr = f(r)
        if fr < vals[0]:
            e = c + 2 * (c - pts[-1])
            fe = f(e)
            pts[-1], vals[-1] = (e, fe) if fe < fr else (r, fr)
        elif fr < vals[-2]:
            pts[-1], vals[-1] = r, fr
        else:
            k = c + 0.5 * (pts[-1] - c)
            fk = f(k)
            if fk < vals[-1]:
                pts[-1], vals[-1] = k, fk
            else:
                pts = [pts[0] + 0.5 * (p - pts[0]) for p in pts]
                vals = [f(p) for p in pts]
    i = int(np.argmin(vals))
    return pts[i], vals[i]


def main():
    xs, ts, bs = x[SUB], truth[SUB], bits[SUB]
    best = None
    for r in [0x5F375A86, 0x5F3759DF, 0x5F1FFFF9, 0x5F200000, 0x5F1FFFF0]:
        start = [1.5, 0.5] if r > 0x5F300000 else [1.68, 0.70]
        p, v = nelder_mead(lambda p: worst(step(guess(r, bs), xs, *p), ts), start, [0.01, 0.01])
        print(f"R {r:#x}: first step a {f32(p[0])!r} b {f32(p[1])!r}, largest error {v:.3e}")
        if best is None or v < best[2]:
            best = (r, p, v)
    r, (a1, b1), _ = best
    y1 = step(guess(r), x, a1, b1)
    q, _ = nelder_mead(lambda p: worst(step(y1[SUB], xs, *p), ts), [1.5, 0.5], [1e-4, 1e-4])
    # Then unit-in-the-last-place moves of a2 and b2, judged on every float.
    a2, b2 = f32(q[0]), f32(q[1])
    e = worst(step(y1, x, a2, b2), truth)
    moved = True
    while moved:
        moved = False
        for da, db in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (-1, -1), (1, -1), (-1, 1)]:
            ca = (np.array([a2]).view(np.uint32) + np.uint32(da) if da >= 0 else np.array([a2]).view(np.uint32) - np.uint32(-da)).view(np.float32)[0]
            cb = (np.array([b2]).view(np.uint32) + np.uint32(db) if db >= 0 else np.array([b2]).view(np.uint32) - np.uint32(-db)).view(np.float32)[0]
            ce = worst(step(y1, x, ca, cb), truth)
            if ce < e:
                a2, b2, e, moved = ca, cb, ce, True
    y2 = step(y1, x, a2, b2)
    print(f"chosen: R {r:#x}, a1 {f32(a1)!r} b1 {f32(b1)!r}, a2 {f32(a2)!r} b2 {f32(b2)!r}")
    print(f"largest relative error over every float in [1, 4): after one step {worst(y1, truth):.3e}, after two {worst(y2, truth):.3e}")
    y = guess(0x5F375A86)
    for _ in range(3):
        y = step(y, x, 1.5, 0.5)
    print(f"three Newton steps (a = 3/2, b = 1/2, fused as above) from R 0x5f375a86: {worst(y, truth):.3e}")


if __name__ == "__main__":
    main()
