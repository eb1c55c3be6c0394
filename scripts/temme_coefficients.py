"""temme_coefficients.py - the Taylor coefficients in eta of Temme's c_k(eta)
(DLMF 8.12.9-8.12.11), in exact rational arithmetic, printed as the C table of
core/incomplete.c (k = 0..9, eta^0..eta^21).

lambda(eta) comes from reverting eta^2 / 2 = mu - log(1 + mu), mu = lambda - 1;
c_0 = 1 / mu - 1 / eta and c_k = (1 / eta) c_{k-1}' + (-1)^k g_k / mu, where
g_k (Stirling's series of Gamma) is whatever cancels the pole at eta = 0: the
script checks that g_1..g_4 come out as 1/12, 1/288, -139/51840, -571/2488320.
"""
from fractions import Fraction as F
N = 48  # series order in eta
def mul(a, b, n=N):
    r = [F(0)] * n
    for i, x in enumerate(a[:n]):
        if x:
            for j, y in enumerate(b[:n - i]):
                r[i + j] += x * y
    return r
def inv(a, n=N):  # 1 / a, a[0] != 0
    r = [F(0)] * n
    r[0] = 1 / a[0]
    for k in range(1, n):
        s = sum(a[j] * r[k - j] for j in range(1, min(k, len(a) - 1) + 1))
        r[k] = -s / a[0]
    return r
def sqrt_series(a, n=N):  # a[0] == 1
    r = [F(0)] * n
    r[0] = F(1)
    for k in range(1, n):
        s = sum(r[j] * r[k - j] for j in range(1, k))
        r[k] = (a[k] - s) / 2
    return r
# 2 (mu - ln(1 + mu)) / mu^2 = sum_{n>=2} 2 (-1)^n mu^(n-2) / n
g = [F(2 * (-1) ** n, n) for n in range(2, N + 2)]
h = sqrt_series(g)
eta_of_mu = [F(0)] + h[:N - 1]  # eta = mu h(mu)
# revert: mu = sum m_k eta^k, by iteration mu = eta / h(mu)
mu = [F(0), F(1)] + [F(0)] * (N - 2)
for it in range(N):
    # compose h(mu(eta))
    comp = [F(0)] * N
    p = [F(1)] + [F(0)] * (N - 1)
    for k in range(N):
        if h[k]:
            comp = [c + h[k] * q for c, q in zip(comp, p)]
        p = mul(p, mu)
    ih = inv(comp)
    new = [F(0)] + ih[:N - 1]
    if new == mu:
        break
    mu = new
# 1/mu as (1/eta) * q(eta), q = inverse of mu/eta
q = inv(mu[1:] + [F(0)])
# c_0 = (q - 1)/eta, regular
c = [[(q[k + 1]) for k in range(N - 2)]]
gk = [F(1)]
for k in range(1, 10):
    prev = c[-1]
    d = [prev[j + 1] * (j + 1) for j in range(len(prev) - 1)]  # derivative
    # (1/eta) d: coefficient of eta^-1 is d[0]; regular part d[1:] shifted
    g_k = -d[0] * (-1) ** k  # cancellation of eta^-1 with (-1)^k g_k / mu
    gk.append(g_k)
    reg = [d[j + 1] for j in range(len(d) - 1)]
    # (-1)^k g_k / mu = (-1)^k g_k (q / eta): regular part q[1:]
    reg = [r + (-1) ** k * g_k * q[j + 1] for j, r in enumerate(reg[:len(q) - 1])]
    c.append(reg)
assert gk[1:5] == [F(1, 12), F(1, 288), F(-139, 51840), F(-571, 2488320)], gk[:5]
for k in range(10):
    print("    {", ", ".join("%.17g" % float(x) for x in c[k][:22]), "},")
