"""The two-stage pair loops (sph.scheme.gather) against an all-pairs NumPy evaluation.

The compiled passes gather each particle's candidates into a scratch block and evaluate
them in one branch-free loop, where the support test is a select. Here the same equations
are written independently as dense N x N NumPy arrays (every pair, no neighbour list) and
compared on a random solid state: jittered positions, smoothing lengths varying by 2x,
random velocities and stresses, damage-free. The neighbour lists carry a large skin
(0.5, so a third of the candidates lie outside the support) and the comparison must hold
to round-off: 1e-12 relative to the largest value of each field (the sums have ~60 terms
of mixed sign in double precision; the fast-math reassociation reorders them, which
changes results at ~1e-15 per term).
"""
import numpy as np

from sph.kernels import CUBIC_SPLINE, SUPPORT, kernel_value
from sph.neighbours import NeighbourList
from sph.scheme.artificial_viscosity import MU_EPSILON
from sph.scheme.fluid import DENSITY_CONTINUITY, fluid_density_pass, fluid_force_pass
from sph.scheme.solid import solid_density_pass, solid_force_pass

TOL = 1e-12


def _state(n=400, seed=4):
    rng = np.random.default_rng(seed)
    side = round(n ** (1 / 3))
    g = (np.arange(side) + 0.5) / side
    pos = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    pos += 0.15 / side * rng.standard_normal(pos.shape)
    n = pos.shape[0]
    h = 1.2 / side * (1.0 + rng.random(n))
    vel = rng.standard_normal((n, 3))
    mass = np.full(n, 1.0 / n) * (1.0 + 0.2 * rng.random(n))
    rho = 1.0 + 0.3 * rng.random(n)
    return pos, vel, mass, h, rho


def _pairs(pos, h):
    """Dense pair geometry: dx[i, j] = x_i - x_j, r, h_ij, W, F = (dW/dr)/r, inside."""
    dx = pos[:, None, :] - pos[None, :, :]
    r = np.linalg.norm(dx, axis=-1)
    h_ij = 0.5 * (h[:, None] + h[None, :])
    q = r / h_ij
    norm = 1.0 / (np.pi * h_ij ** 3)
    w = norm * (0.25 * np.clip(2 - q, 0, None) ** 3 - np.clip(1 - q, 0, None) ** 3)
    dwdr = norm / h_ij * np.where(q < 1, -3 * q + 2.25 * q * q,
                                  -0.75 * np.clip(2 - q, 0, None) ** 2)
    inside = (q < SUPPORT) & ~np.eye(len(h), dtype=bool)
    f = np.where(inside, dwdr / np.where(r > 0, r, 1.0), 0.0)
    return dx, r, h_ij, np.where(inside, w, 0.0), f, inside


def _lists(pos, h, skin=0.5):
    nl = NeighbourList(pos.shape[0], skin=skin)
    nl.build(pos, h, 3)
    cand = nl.neighbour_count.sum()
    _, _, _, _, _, inside = _pairs(pos, h)
    assert cand > 1.3 * inside.sum(), "the skin must put candidates outside the support"
    return nl


def _close(a, b):
    return np.max(np.abs(a - b)) <= TOL * np.max(np.abs(b))


def test_solid_density_pass_equals_all_pairs():
    pos, vel, mass, h, rho = _state()
    n = pos.shape[0]
    nl = _lists(pos, h)
    drho = np.zeros(n)
    grad_v = np.zeros((n, 3, 3))
    div = np.zeros(n)
    curl = np.zeros(n)
    pairs = np.zeros(n, dtype=np.int64)
    density = rho.copy()
    solid_density_pass(CUBIC_SPLINE, False, False, 3, pos, vel, mass, h, density,
                       nl.neighbours, nl.neighbour_start, nl.neighbour_count, drho, grad_v, div, curl, pairs,
                       np.arange(n))
    dx, r, h_ij, w, f, inside = _pairs(pos, h)
    g = f[..., None] * dx                               # grad_i W_ij
    v_ji = vel[None, :, :] - vel[:, None, :]            # v_j - v_i
    ref_drho = -np.einsum("j,ija,ija->i", mass, v_ji, g)
    ref_grad = np.einsum("j,ija,ijb->iab", mass / rho, v_ji, g)
    assert np.array_equal(pairs, inside.sum(1))
    assert _close(drho, ref_drho)
    assert _close(grad_v, ref_grad)
    assert _close(div, np.trace(ref_grad, axis1=1, axis2=2))
    assert np.array_equal(density, rho)                 # continuity: density untouched
    # summation variant writes sum_j m_j W_ij + m_i W(0, h_i)
    solid_density_pass(CUBIC_SPLINE, True, False, 3, pos, vel, mass, h, density,
                       nl.neighbours, nl.neighbour_start, nl.neighbour_count, drho, grad_v, div, curl, pairs,
                       np.arange(n))
    self_w = np.array([kernel_value(CUBIC_SPLINE, 3, 0.0, hi) for hi in h])
    assert _close(density, w @ mass + mass * self_w)


def test_solid_force_pass_equals_all_pairs():
    pos, vel, mass, h, rho = _state(seed=5)
    n = pos.shape[0]
    rng = np.random.default_rng(6)
    nl = _lists(pos, h)
    p_eff = rng.random(n)
    s = rng.standard_normal((n, 3, 3))
    s = 0.5 * (s + s.transpose(0, 2, 1))
    s -= np.trace(s, axis1=1, axis2=2)[:, None, None] / 3 * np.eye(3)
    c = 1.0 + rng.random(n)
    div = rng.standard_normal(n)
    curl = rng.random(n)
    alpha, beta = 1.0, 2.0
    acc = np.zeros((n, 3))
    du = np.zeros(n)
    vsig = np.zeros(n)
    solid_force_pass(CUBIC_SPLINE, False, 3, pos, vel, mass, h, rho, p_eff, s, c, div, curl,
                     nl.neighbours, nl.neighbour_start, nl.neighbour_count, alpha, beta, True, False, np.zeros(1),
                     np.zeros((1, 3, 3)), 4.0, acc, du, vsig, np.arange(n))
    dx, r, h_ij, w, f, inside = _pairs(pos, h)
    g = f[..., None] * dx
    sigma = (s - p_eff[:, None, None] * np.eye(3)) / (rho ** 2)[:, None, None]
    a_div = np.abs(div)
    bal = a_div / (a_div + curl + 1e-4 * c / h)
    v_ij = vel[:, None, :] - vel[None, :, :]
    vdotx = np.einsum("ija,ija->ij", v_ij, dx)
    mu = h_ij * np.minimum(vdotx, 0) / (r * r + MU_EPSILON * h_ij ** 2)
    c_ij = 0.5 * (c[:, None] + c[None, :])
    rho_ij = 0.5 * (rho[:, None] + rho[None, :])
    visc = (-alpha * c_ij * mu + beta * mu * mu) / rho_ij * 0.5 * (bal[:, None] + bal[None, :])
    t = sigma[:, None] + sigma[None, :] - visc[..., None, None] * np.eye(3)
    ref_acc = np.einsum("j,ijab,ijb->ia", mass, t, g)
    own = np.einsum("iab,ija,ijb->ij", sigma, v_ij, g)
    ref_du = np.einsum("j,ij->i", mass, -own + 0.5 * visc * np.einsum("ija,ija->ij", v_ij, g))
    pair_vsig = np.where(inside, c[:, None] + c[None, :]
                         - 3 * np.minimum(vdotx, 0) / np.where(r > 0, r, 1.0), 0.0)
    assert _close(acc, ref_acc)
    assert _close(du, ref_du)
    assert np.allclose(vsig, np.maximum(c, pair_vsig.max(1)), rtol=1e-14, atol=0)
    # conservation holds pair by pair: sum m a = 0 and sum m (du + v . a) = 0
    assert np.abs(mass @ acc).max() < 1e-12 * np.abs(mass[:, None] * acc).sum(0).max()
    work = mass * (du + np.einsum("ia,ia->i", vel, acc))
    assert abs(work.sum()) < 1e-12 * np.abs(work).sum()


def test_fluid_passes_equal_all_pairs():
    pos, vel, mass, h, rho = _state(seed=7)
    n = pos.shape[0]
    rng = np.random.default_rng(8)
    nl = _lists(pos, h)
    drho = np.zeros(n)
    div = np.zeros(n)
    curl = np.zeros(n)
    pairs = np.zeros(n, dtype=np.int64)
    fluid_density_pass(CUBIC_SPLINE, False, 3, DENSITY_CONTINUITY, pos, vel, mass, h, rho,
                       nl.neighbours, nl.neighbour_start, nl.neighbour_count, np.zeros(n), drho, div, curl,
                       pairs, np.arange(n))
    dx, r, h_ij, w, f, inside = _pairs(pos, h)
    g = f[..., None] * dx
    v_ij = vel[:, None, :] - vel[None, :, :]
    ref_drho = np.einsum("j,ija,ija->i", mass, v_ij, g)
    assert _close(drho, ref_drho)
    assert _close(div, -ref_drho / rho)
    ref_curl = np.linalg.norm(np.einsum("j,ija->ia", mass, np.cross(v_ij, g)), axis=1) / rho
    assert _close(curl, ref_curl)
    pressure = rng.random(n)
    c = 1.0 + rng.random(n)
    acc = np.zeros((n, 3))
    du = np.zeros(n)
    vsig = np.zeros(n)
    fluid_force_pass(CUBIC_SPLINE, False, 3, pos, vel, mass, h, rho, pressure, c, div, curl,
                     nl.neighbours, nl.neighbour_start, nl.neighbour_count, 1.0, 2.0, False, False, np.zeros(1),
                     np.zeros(n), 0.0, acc, du, vsig, np.arange(n))
    vdotx = np.einsum("ija,ija->ij", v_ij, dx)
    mu = h_ij * np.minimum(vdotx, 0) / (r * r + MU_EPSILON * h_ij ** 2)
    visc = (-1.0 * 0.5 * (c[:, None] + c[None, :]) * mu + 2.0 * mu * mu) / (
        0.5 * (rho[:, None] + rho[None, :]))
    pr = pressure / rho ** 2
    term = mass[None, :] * (pr[:, None] + pr[None, :] + visc)
    assert _close(acc, -np.einsum("ij,ija->ia", term, g))
    ref_du = np.einsum("j,ij,ij->i", mass, pr[:, None] + 0.5 * visc,
                       np.einsum("ija,ija->ij", v_ij, g))
    assert _close(du, ref_du)
