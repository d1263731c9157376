"""Sub-pixel edge refinement: for a rough segment, the gradient's extremum along the normal at
every 1.5 px along it (bilinear samples every 0.25 px, a parabola through the peak), then a robust
line fit. Prints the refined segment (rough endpoints projected onto the line), the fit's RMS, the
inlier share and the sagitta of a quadratic fit (bowing: distortion or a curved edge)."""
import cv2, numpy as np, json, os, sys

_cache = {}
def image(n):
    if n not in _cache:
        g = cv2.imread(os.path.join(os.environ.get('CITYWALL_TEST_DATA', '../shared/data'), 'facades/sceaux_castle_100_%s.jpg') % n).astype(np.float32)
        g = g.mean(axis=2)
        _cache[n] = cv2.GaussianBlur(g, (0, 0), 1.0)
    return _cache[n]

def refine(n, p0, p1, band=10.0, polarity=0, step=1.5, ridge=False):
    g = image(n)
    p0, p1 = np.array(p0, float), np.array(p1, float)
    d = p1 - p0; L = np.linalg.norm(d); d /= L
    nrm = np.array([-d[1], d[0]])
    ts = np.arange(0, L + 1e-9, step)
    ss = np.arange(-band, band + 1e-9, 0.25)
    P = p0[None, None, :] + ts[:, None, None] * d[None, None, :] + ss[None, :, None] * nrm[None, None, :]
    prof = cv2.remap(g, P[..., 0].astype(np.float32), P[..., 1].astype(np.float32), cv2.INTER_LINEAR)
    der = prof.copy() if ridge else np.gradient(prof, axis=1)
    if polarity == 0:
        polarity = 1 if np.abs(der.max(axis=1)).sum() > np.abs(der.min(axis=1)).sum() else -1
    der = der * polarity
    k = der.argmax(axis=1)
    pts, strength = [], []
    for i, j in enumerate(k):
        if j == 0 or j == len(ss) - 1: continue
        a, b, c = der[i, j - 1], der[i, j], der[i, j + 1]
        den = a - 2 * b + c
        off = 0.5 * (a - c) / den if den != 0 else 0.0
        s = ss[j] + off * 0.25
        pts.append(p0 + ts[i] * d + s * nrm); strength.append(b)
    pts = np.array(pts); strength = np.array(strength)
    keep = strength > 0.25 * np.median(strength)
    for _ in range(6):
        q = pts[keep]
        c = q.mean(axis=0); u, sv, vt = np.linalg.svd(q - c); dirn = vt[0]; nn = vt[1]
        r = (pts - c) @ nn
        mad = np.median(np.abs(r[keep])) * 1.4826 + 1e-3
        keep = (np.abs(r) < max(3 * mad, 0.3)) & (strength > 0.25 * np.median(strength))
    q = pts[keep]; r = (q - c) @ nn; t = (q - c) @ dirn
    A = np.stack([t * t, t, np.ones_like(t)], 1); coef = np.linalg.lstsq(A, r, rcond=None)[0]
    half = (t.max() - t.min()) / 2
    sag = coef[0] * half * half
    e0 = c + ((p0 - c) @ dirn) * dirn; e1 = c + ((p1 - c) @ dirn) * dirn
    return dict(seg=[round(float(v), 2) for v in (*e0, *e1)], rms=float(np.sqrt(np.mean(r * r))),
                inliers=float(keep.mean()), sag=float(sag), polarity=polarity, pts=q)

if __name__ == '__main__':
    n = sys.argv[1]; v = list(map(float, sys.argv[2:6])); band = float(sys.argv[6]) if len(sys.argv) > 6 else 10
    r = refine(n, v[:2], v[2:4], band)
    print(r['seg'], 'rms %.2f inl %.2f sag %.2f pol %d' % (r['rms'], r['inliers'], r['sag'], r['polarity']))
