"""Every estimator of tracklab again, in numpy, from its paper's definition (not from the C):
one function per estimator, NAME(mu, params, n, rng) -> n independent samples Y of the
transmittance of [0, 1], where mu is the extinction (a vectorised function of z), params
the estimator's parameters by their names in tracklab's CSV (mubar, mu_c, steps, p_z,
cmf_threshold) and rng a numpy Generator.

The collision-process estimators see the tentative collisions of rate mubar on [0, 1] as a
Poisson process: a Poisson(mubar) count of independent uniform points. Where the estimate
is a product over the collisions (ratio tracking, delta and weighted delta tracking) their
order does not matter, and a walk that stops at its first absorption scores the same 0 as
the product over all of them; next-flight sums over the collisions in order, so it sorts
them. The estimators on their own points (ray marching and its relatives) draw them from
their strata or combs. Samples are rows of padded arrays: a row's unused entries are
masked (mu is evaluated there too, at uniform points, and never used)."""

import math

import numpy as np


def collisions(rng, n, mubar):
    """Each of n samples' tentative collisions: points (n, width) and which are present."""
    count = rng.poisson(mubar, n)
    width = max(int(count.max()), 1)
    points = rng.random((n, width))
    return points, np.arange(width) < count[:, None]


def rrt(mu, params, n, rng):
    """Residual ratio tracking (Novak, Selle, Jarosz 2014): the control's exp(-mu_c) times
    the product of 1 - (mu(x) - mu_c) / mubar over the tentative collisions x."""
    mubar, mu_c = params["mubar"], params["mu_c"]
    x, present = collisions(rng, n, mubar)
    factor = np.where(present, 1.0 - (mu(x) - mu_c) / mubar, 1.0)
    return math.exp(-mu_c) * np.prod(factor, axis=1)


def delta(mu, params, n, rng):
    """Delta tracking (Woodcock et al. 1965): 1 if no tentative collision is real, each
    real with probability mu(x) / mubar (certainly, where mu > mubar)."""
    x, present = collisions(rng, n, params["mubar"])
    real = present & (rng.random(x.shape) * params["mubar"] < mu(x))
    return (~real.any(axis=1)).astype(float)


def weighted_delta(mu, params, n, rng):
    """Weighted delta tracking (Galtier et al. 2013): with a = (mu(x) - mu_c) / mubar, a
    collision is null with probability q = |1 - a| / (|a| + |1 - a|), the weight then
    multiplied by (1 - a) / q, and otherwise the walk scores 0; exp(-mu_c) times the weight
    on leaving."""
    mubar, mu_c = params["mubar"], params["mu_c"]
    x, present = collisions(rng, n, mubar)
    a = (mu(x) - mu_c) / mubar
    q = np.abs(1.0 - a) / (np.abs(a) + np.abs(1.0 - a))
    null = rng.random(x.shape) < q
    with np.errstate(invalid="ignore"):  # q = 0 (a = 1) is never null: its 0 / 0 is unused
        factor = np.where(present, np.where(null, (1.0 - a) / q, 0.0), 1.0)
    return math.exp(-mu_c) * np.prod(factor, axis=1)


def next_flight(mu, params, n, rng):
    """Next-flight ratio tracking (Novak et al. 2014; Cramer 1978): at the start and at each
    tentative collision x_k in order, the ratio-tracking weight so far times the probability
    exp(-mubar (1 - x_k)) of flying out without another collision, summed; times
    exp(-mu_c)."""
    mubar, mu_c = params["mubar"], params["mu_c"]
    x, present = collisions(rng, n, mubar)
    x = np.sort(np.where(present, x, 2.0), axis=1)  # the absent ones last, still masked
    x = np.minimum(x, 1.0)
    weight = np.cumprod(np.where(present, 1.0 - (mu(x) - mu_c) / mubar, 1.0), axis=1)
    flight = np.where(present, np.exp(-mubar * (1.0 - x)), 0.0)
    return math.exp(-mu_c) * (math.exp(-mubar) + np.sum(weight * flight, axis=1))


def poisson_fixed_order(lam, threshold):
    """D: the least n with the Poisson(lam) CMF(n - 1) >= threshold (CMF(-1) = 0)."""
    n, cmf, pmf = 0, 0.0, math.exp(-lam)
    while cmf < threshold:
        cmf += pmf
        n += 1
        pmf *= lam / n
    return n


def power_series(mu, params, n, rng):
    """The power series about a control (Georgiev et al. 2019, pseries-cmf): with
    lambda = mubar and f = lambda + mu_c - mu,
        T = exp(-lambda - mu_c) sum_k (int f)^k / k!,
    term k estimated by prod_{i <= k} f(x_i) / k! over uniform points (term k extends
    term k - 1), terms up to D always, term k > D kept with probability min(1, lambda / k)
    once term k - 1 was, and divided by its probability P_k of being kept."""
    lam, mu_c = params["mubar"], params["mu_c"]
    fixed = poisson_fixed_order(lam, params["cmf_threshold"])
    order = np.arange(1, fixed + int(4 * lam) + 100)
    keep = np.where(order <= fixed, 1.0, np.minimum(1.0, lam / order))
    kept_probability = np.cumprod(keep)
    # Orders kept with probability below 1e-15 are left out: a sample reaches one with that
    # probability (the rows of a check use none of them, but for a chance of 1e-9).
    width = int(np.searchsorted(-kept_probability, -1e-15))
    order, keep, kept_probability = order[:width], keep[:width], kept_probability[:width]
    x = rng.random((n, width))
    kept = np.cumprod(rng.random((n, width)) < keep, axis=1).astype(bool)
    terms = np.cumprod((lam + mu_c - mu(x)) / order, axis=1) / kept_probability
    return math.exp(-lam - mu_c) * (1.0 + np.sum(np.where(kept, terms, 0.0), axis=1))


URM_MAX_ORDER = 24  # the program's cap on K, where P(K > cap) < 1e-19


def urm_order_tail(p_z):
    """P(K >= k), k = 0..cap: K = 0 with probability p_z, otherwise orders 1 and 2, and past
    them order k with probability 2 / k given order k - 1."""
    tail = [1.0]
    for k in range(1, URM_MAX_ORDER + 1):
        tail.append(1.0 - p_z if k <= 2 else tail[-1] * 2.0 / k)
    return np.array(tail)


def elementary_symmetric(y):
    """e_0..e_m of the m values in each row of y: the coefficients of prod_j (1 + y_j t)."""
    e = np.zeros((y.shape[0], y.shape[1] + 1))
    e[:, 0] = 1.0
    for j in range(y.shape[1]):
        e[:, 1:] = e[:, 1:] + y[:, j : j + 1] * e[:, :-1]
    return e


def unbiased_ray_marching(mu, params, n, rng):
    """Unbiased ray marching (Kettunen, d'Eon, Pantaleoni, Novak 2021): an order K, then
    K + 1 combs of M equidistant lookups with one random offset each, X_i = (1/M)
    sum_j mu((j + u_i) / M). With each comb i in turn as the control, the K differences
    y_j = X_i - X_j and their elementary symmetric means m_k = e_k / binom(K, k),
        T_i = exp(-X_i) sum_{k <= K} m_k / (k! P(K >= k)),
    and the sample is the mean of the T_i."""
    steps, p_z = int(params["steps"]), params["p_z"]
    tail = urm_order_tail(p_z)
    orders = rng.choice(URM_MAX_ORDER + 1, size=n, p=-np.diff(np.append(tail, 0.0)))
    out = np.empty(n)
    for order in np.unique(orders):
        rows = np.flatnonzero(orders == order)
        offsets = rng.random((rows.size, order + 1, 1))
        depth = np.mean(mu((np.arange(steps) + offsets) / steps), axis=2)
        coefficient = np.array([1.0 / (math.factorial(k) * math.comb(order, k) * tail[k])
                                for k in range(order + 1)])
        total = np.zeros(rows.size)
        for i in range(order + 1):
            others = np.delete(depth, i, axis=1)
            e = elementary_symmetric(depth[:, i : i + 1] - others)
            total += np.exp(-depth[:, i]) * (e @ coefficient)
        out[rows] = total / (order + 1)
    return out


def stratified_depth(mu, steps, n, rng):
    """n estimates of int mu from one jittered lookup in each of `steps` equal strata."""
    return np.mean(mu((np.arange(steps) + rng.random((n, steps))) / steps), axis=1)


def ray_marching(mu, params, n, rng):
    """Jittered ray marching: exp(-X) of one stratified estimate X of the optical depth."""
    return np.exp(-stratified_depth(mu, int(params["steps"]), n, rng))


def jackknife(mu, params, n, rng):
    """Jackknife transmittance (Peters 2025): two independent stratified estimates X1, X2
    and Y = cos(|X1 - X2| / 2) exp(-(X1 + X2) / 2)."""
    first = stratified_depth(mu, int(params["steps"]), n, rng)
    second = stratified_depth(mu, int(params["steps"]), n, rng)
    return np.cos(np.abs(first - second) / 2.0) * np.exp(-(first + second) / 2.0)


# By tracklab's estimator name.
ESTIMATORS = {
    "rrt": rrt,
    "delta": delta,
    "weighted-delta": weighted_delta,
    "next-flight": next_flight,
    "power-series": power_series,
    "unbiased-ray-marching": unbiased_ray_marching,
    "ray-marching": ray_marching,
    "jackknife": jackknife,
}
