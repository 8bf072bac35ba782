"""Float polynomials in dense power form: basis matrices, Horner, batched real roots,
2-D arithmetic.

A univariate polynomial is the array of its power coefficients, lowest degree first;
a bivariate one the 2-D array ``c[i, j]`` of ``s^i t^j``. Bernstein coefficients
become power ones by the exact matrices of ``poly.basis`` (taken as floats and
cached). Real roots come from companion matrices (one at a time, or batched over
many rows with numpy's eigenvalue routine), Newton-polished, clipped to the interval
and de-duplicated; they are float approximations (the exact counterpart is
``poly.exact``).
"""
import numpy as np

from freecad_cagd.core.poly.basis import bernstein_to_power
from freecad_cagd.core.precision import ROOT_IMAGINARY, ROOT_SLACK

_MATRICES = {}


def bernstein_to_power_matrix(n):
    """Float matrix ``M`` with ``a = M @ b`` (power coefficients from Bernstein ones), degree n."""
    if n not in _MATRICES:
        cols = [bernstein_to_power([1 if k == j else 0 for k in range(n + 1)]) for j in range(n + 1)]
        _MATRICES[n] = np.array([[float(cols[j][i]) for j in range(n + 1)] for i in range(n + 1)])
    return _MATRICES[n]


def power_coefficients(bernstein):
    """Power-form coefficients ``[..., i, j]`` of ``s^i t^j`` from a Bernstein array ``[..., i, j]``."""
    b = np.asarray(bernstein, dtype=float)
    mu = bernstein_to_power_matrix(b.shape[-2] - 1)
    mv = bernstein_to_power_matrix(b.shape[-1] - 1)
    return np.einsum("ia,...ab,jb->...ij", mu, b, mv)


def poly_eval_1d(coeffs, x):
    """``sum_i coeffs[i] x^i`` (Horner), x scalar or array."""
    out = np.zeros_like(np.asarray(x, dtype=float)) + coeffs[-1]
    for c in coeffs[-2::-1]:
        out = out * x + c
    return out


def real_roots(coeffs, a=0.0, b=1.0, slack=1e-12):
    """Real roots in ``[a, b]`` of ``sum coeffs[i] x^i`` (numpy companion matrix, Newton-polished).

    Leading coefficients negligible against the largest are dropped; an identically
    zero polynomial returns ``None``."""
    c = np.asarray(coeffs, dtype=float)
    scale = np.max(np.abs(c)) if c.size else 0.0
    if scale == 0.0:
        return None
    c = c / scale
    top = len(c) - 1
    while top > 0 and abs(c[top]) < 1e-13:
        top -= 1
    if top == 0:
        return np.zeros(0)
    roots = np.roots(c[top::-1])
    real = roots[np.abs(roots.imag) <= ROOT_IMAGINARY * (1 + np.abs(roots))].real
    real = real[(real >= a - ROOT_SLACK) & (real <= b + ROOT_SLACK)]
    if real.size == 0:
        return real
    dc = c[1:top + 1] * np.arange(1, top + 1)
    for _ in range(3):
        f = poly_eval_1d(c[:top + 1], real)
        df = poly_eval_1d(dc, real)
        ok = np.abs(df) > 1e-300
        real = np.where(ok, real - np.where(ok, f / np.where(ok, df, 1.0), 0.0), real)
    real = np.sort(real[(real >= a - slack) & (real <= b + slack)])
    real = np.clip(real, a, b)
    if real.size > 1:  # a double root found twice
        keep = np.concatenate(([True], np.diff(real) > 1e-10))
        real = real[keep]
    return real


def batch_real_roots(coeffs, a=0.0, b=1.0):
    """Real roots in ``[a, b]`` of many polynomials at once: rows of ``coeffs`` (m, n+1),
    power coefficients (low degree first). Batched companion-matrix eigenvalues and
    Newton polish; rows whose leading coefficient is negligible, or identically zero,
    go through :func:`real_roots` (``None`` for a zero row). Returns a list of arrays."""
    c = np.asarray(coeffs, dtype=float)
    m, n1 = c.shape
    out = [None] * m
    scale = np.max(np.abs(c), axis=1)
    lead = np.abs(c[:, -1])
    good = (scale > 0) & (lead > 1e-10 * scale) & (n1 > 1)
    for i in np.nonzero(~good)[0]:
        out[i] = real_roots(c[i], a, b)
    idx = np.nonzero(good)[0]
    if idx.size == 0:
        return out
    deg = n1 - 1
    mon = c[idx, :-1] / c[idx, -1:]
    comp = np.zeros((idx.size, deg, deg))
    comp[:, 0, :] = -mon[:, ::-1]
    if deg > 1:
        comp[:, np.arange(1, deg), np.arange(deg - 1)] = 1.0
    roots = np.linalg.eigvals(comp)
    sel = ((np.abs(roots.imag) <= ROOT_IMAGINARY * (1 + np.abs(roots))) & (roots.real >= a - ROOT_SLACK)
           & (roots.real <= b + ROOT_SLACK))
    r = np.where(sel, roots.real, np.nan)
    cn = c[idx] / scale[idx, None]
    dcn = cn[:, 1:] * np.arange(1, n1)
    for _ in range(3):
        f = np.zeros_like(r)
        df = np.zeros_like(r)
        for k in range(deg, -1, -1):
            f = f * r + cn[:, k:k + 1]
        for k in range(deg - 1, -1, -1):
            df = df * r + dcn[:, k:k + 1]
        with np.errstate(all="ignore"):
            step = np.where(np.abs(df) > 1e-300, f / df, 0.0)
        r = r - np.where(np.isfinite(step), step, 0.0)
    r = np.sort(np.where(np.isfinite(r) & (r >= a - 1e-12) & (r <= b + 1e-12), r, np.nan), axis=1)
    r = np.minimum(np.maximum(r, a), b)
    dup = np.zeros(r.shape, bool)
    dup[:, 1:] = np.diff(r, axis=1) <= 1e-10
    r[dup] = np.nan
    counts = np.count_nonzero(~np.isnan(r), axis=1)
    for row, i in enumerate(idx):
        x = r[row]
        out[i] = x[~np.isnan(x)] if counts[row] else _EMPTY
    return out


_EMPTY = np.zeros(0)


def line_polynomials(c, xs, ys):
    """Restrictions of ``c`` (power [i, j]) to the lines s = x (x in xs) and t = y (y in ys):
    an array of univariate power coefficients per line (in t for s-lines, in s for
    t-lines), each of its natural length (no padded leading zeros)."""
    c = np.asarray(c, float)
    along_t = power_rows(np.asarray(xs, float).reshape(-1), c.shape[0]) @ c  # sum_i c[i, j] x^i
    along_s = power_rows(np.asarray(ys, float).reshape(-1), c.shape[1]) @ c.T  # sum_j c[i, j] y^j
    return list(along_t) + list(along_s)


def multiply2(a, b):
    """Product of two 2-D power coefficient arrays."""
    out = np.zeros((a.shape[0] + b.shape[0] - 1, a.shape[1] + b.shape[1] - 1))
    for i in range(a.shape[0]):
        for j in range(a.shape[1]):
            if a[i, j] != 0.0:
                out[i:i + b.shape[0], j:j + b.shape[1]] += a[i, j] * b
    return out


def diff_s(a):
    """The derivative in s of a 2-D power coefficient array."""
    return (a[1:, :] * np.arange(1, a.shape[0])[:, None]) if a.shape[0] > 1 else np.zeros((1, a.shape[1]))


def diff_t(a):
    """The derivative in t of a 2-D power coefficient array."""
    return (a[:, 1:] * np.arange(1, a.shape[1])[None, :]) if a.shape[1] > 1 else np.zeros((a.shape[0], 1))


def subtract2(a, b):
    """``a - b`` of 2-D power coefficient arrays of any shapes."""
    out = np.zeros((max(a.shape[0], b.shape[0]), max(a.shape[1], b.shape[1])))
    out[:a.shape[0], :a.shape[1]] += a
    out[:b.shape[0], :b.shape[1]] -= b
    return out


def power_rows(x, n):
    """Rows ``x^0 .. x^(n-1)`` (k, n) of a 1-D array ``x`` (built power by power in contiguous
    rows of the transpose, which it returns a view of)."""
    x = np.asarray(x, dtype=float).reshape(-1)
    p = np.empty((n, x.size))
    p[0] = 1.0
    for i in range(1, n):
        np.multiply(p[i - 1], x, out=p[i])
    return p.T


def eval2(c, s, t):
    """``sum c[i, j] s^i t^j`` for scalars or equal-shape arrays ``s, t``."""
    s = np.asarray(s, dtype=float)
    t = np.asarray(t, dtype=float)
    shape = np.broadcast(s, t).shape
    S = power_rows(np.broadcast_to(s, shape).ravel(), c.shape[0])
    T = power_rows(np.broadcast_to(t, shape).ravel(), c.shape[1])
    return np.einsum("kq,kq->k", S @ c, T).reshape(shape)
