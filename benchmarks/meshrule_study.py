"""Calibration study of fem.meshrule (run by hand; prints tables; the numbers are in
fem/meshrule/calibration.py's docstring). Parts: estimate, default, sweep, edges, random.

python benchmarks/meshrule_study.py [part]
"""
import os
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import sys, time, math, json
import numpy as np
import fem
from sandwich.model import Beam, Layer, Material
from fem.exact import simply_supported_modes
from fem import meshrule as mr

SS = ("simply-supported", "simply-supported")
MAT = {
    "steel": Material("steel", 200e9, 0.3, 7800.0),
    "al": Material("al", 70e9, 0.33, 2700.0),
    "gfrp": Material("gfrp", 25e9, 0.28, 1900.0, eta=0.004),
    "cfrp": Material("cfrp", 70e9, 0.3, 1600.0, eta=0.002),
    "gc": Material("gc", 36e9, 0.3, 4400.0),
}

def core(E, G, nu, rho, eta):
    return Material("core", E, nu, rho, G=G, eta=eta)

# beams spanning the documented ranges (name: L, top, t_t, core(E,G,nu,rho,eta), c, bottom, t_b)
BEAMS = {
  "appB":      (0.3, "gc", 0.5e-3, (50e6, 20e6, 0.25, 52.06, 0.05), 19.05e-3, "gc", 0.5e-3),
  "asym":      (0.5, "al", 1.2e-3, (80e6, 25e6, 0.3, 80.0, 0.08), 15e-3, "gfrp", 0.6e-3),
  "thin_long": (2.0, "al", 0.2e-3, (5e6, 2e6, 0.25, 30.0, 0.5), 3e-3, "cfrp", 0.2e-3),
  "thick_short": (0.1, "steel", 5e-3, (500e6, 180e6, 0.35, 300.0, 0.1), 60e-3, "steel", 5e-3),
  "stiff_thin": (1.0, "steel", 0.5e-3, (500e6, 150e6, 0.3, 200.0, 0.02), 10e-3, "al", 2e-3),
  "soft_thick": (0.5, "cfrp", 1e-3, (5e6, 1.5e6, 0.4, 40.0, 0.3), 60e-3, "cfrp", 1e-3),
  "gfrp_mid":  (1.0, "gfrp", 2e-3, (100e6, 35e6, 0.3, 100.0, 0.05), 30e-3, "gfrp", 2e-3),
  "short_thinskin": (0.1, "al", 0.2e-3, (20e6, 8e6, 0.25, 60.0, 0.2), 3e-3, "gc", 0.2e-3),
}

def make(name, spec=None, width=0.02):
    L, mt, tt, cp, c, mb, tb = spec or BEAMS[name]
    return Beam(name, L, width, Layer(MAT[mt], tt), Layer(core(*cp), c), Layer(MAT[mb], tb))

_EXACT = {}
def exact(beam, n):
    key = (beam.name, n, beam.length)
    if key not in _EXACT:
        fmax = 1.05 * mr.wave_estimate(beam, max(1, n // 4), SS).frequency_hz
        modes = simply_supported_modes(beam, fmax)
        while len(modes) < n:
            fmax *= 1.3
            modes = simply_supported_modes(beam, fmax)
        _EXACT[key] = modes[:n + 1]
    return _EXACT[key]

def errors(beam, n, mesh, element="q9", edges=SS):
    ex = exact(beam, n)
    t = time.time()
    s = fem.solve(beam, edges, n, element=element, nx=mesh[0], ny_skin=mesh[1], ny_core=mesh[2])
    dt = time.time() - t
    f = s.frequency_hz[s.elastic]
    eta = s.loss_factor[s.elastic] if hasattr(s, "loss_factor") else None
    fe = np.array([m.frequency_hz for m in ex[:n]])
    ee = np.array([m.loss_factor for m in ex[:n]])
    # pair each FE mode with the nearest exact eigenvalue (complex: loss factors tell
    # near-coincident modes of different branches apart)
    lam_fe = s.eigenvalues[s.elastic]
    lam_ex = np.array([m.eigenvalue for m in ex])
    idx = np.array([int(np.argmin(np.abs(lam_ex - l) / abs(l))) for l in lam_fe])
    fe = np.array([ex[i].frequency_hz for i in idx]); ee = np.array([ex[i].loss_factor for i in idx])
    ef = f / fe - 1
    etamax = max(l.material.eta for l in beam.layers)
    floor = max(0.01 * etamax, 1e-12)
    eeta = (eta - ee) / np.maximum(np.abs(ee), floor) if eta is not None else np.zeros(n)
    return ef, eeta, dt, s

if __name__ == "__main__":
    part = sys.argv[1] if len(sys.argv) > 1 else "estimate"
    if part == "estimate":
        for name in BEAMS:
            b = make(name)
            for n in (1, 10, 40):
                w = mr.wave_estimate(b, n, SS)
                ex = exact(b, n)
                print(f"{name:15s} n={n:2d} est {w.frequency_hz:10.1f} exact {ex[n-1].frequency_hz:10.1f} "
                      f"(n,br)={ex[n-1].n},{ex[n-1].branch} wave={w.wave} halfwave={1e3*w.half_wavelength:.3g}mm "
                      f"L/sl={b.length/mr.shear_lag_length(b):.3g} plan={mr.mesh_plan('q9', n, b, SS).mesh}")

    if part == "default":
        ns = [int(a) for a in sys.argv[2].split(",")] if len(sys.argv) > 2 else [10, 40]
        names = sys.argv[3].split(",") if len(sys.argv) > 3 else list(BEAMS)
        scale = float(sys.argv[4]) if len(sys.argv) > 4 else 1.0
        el = sys.argv[5] if len(sys.argv) > 5 else "q9"
        for name in names:
            b = make(name)
            for n in ns:
                plan = mr.mesh_plan(el, n, b, SS)
                nx, nsk, nc = plan.mesh
                mesh = (max(1, round(scale * nx)), nsk, nc)
                ef, ee, dt, s = errors(b, n, mesh, el)
                i = int(np.argmax(np.abs(ef))); j = int(np.argmax(np.abs(ee)))
                print(f"{name:15s} {el} n={n:2d} mesh={mesh} dofs={mr.dofs(el, *mesh)} {dt:5.1f}s "
                      f"max|df|={abs(ef[i]):.1e} (mode {i+1}) max|deta|={abs(ee[j]):.1e} (mode {j+1}) "
                      f"needs={plan.nx_needs} wave={plan.wave.wave}", flush=True)

    if part == "sweep":
        ns = [int(a) for a in sys.argv[2].split(",")]
        names = sys.argv[3].split(",")
        axis = sys.argv[4]
        scales = [float(a) for a in sys.argv[5].split(",")]
        for name in names:
            b = make(name)
            for n in ns:
                nx, nsk, nc = mr.mesh_plan("q9", n, b, SS).mesh
                for sc in scales:
                    if axis == "x":
                        mesh = (max(1, round(sc * nx)), 2 * nsk, 2 * nc)
                    else:
                        mesh = (2 * nx, nsk, max(1, round(sc * nc)))
                    ef, ee, dt, s = errors(b, n, mesh, "q9")
                    print(f"{name:15s} n={n:2d} axis={axis} scale={sc} mesh={mesh} {dt:5.1f}s "
                          f"max|df|={np.abs(ef).max():.1e} max|deta|={np.abs(ee).max():.1e}", flush=True)

    if part == "edges":
        n = int(sys.argv[2]); names = sys.argv[3].split(",")
        for name in names:
            b = make(name)
            for edges in [tuple(e.split("-")) for e in (sys.argv[4] if len(sys.argv) > 4 else "clamped-clamped,free-free,clamped-free").split(",")]:
                p = mr.mesh_plan("q9", n, b, edges)
                nx, nsk, nc = p.mesh
                t = time.time()
                c = fem.solve(b, edges, n, element="q9", nx=nx, ny_skin=nsk, ny_core=nc)
                fine = fem.solve(b, edges, n, element="q9", nx=2 * nx, ny_skin=2 * nsk, ny_core=2 * nc)
                fc, ff = c.frequency_hz[c.elastic], fine.frequency_hz[fine.elastic]
                ec, ef_ = c.loss_factor[c.elastic], fine.loss_factor[fine.elastic]
                etamax = max(l.material.eta for l in b.layers)
                df = np.abs(fc / ff - 1).max()
                de = (np.abs(ec - ef_) / np.maximum(np.abs(ef_), 0.01 * etamax)).max()
                print(f"{name:15s} {edges} n={n} mesh={p.mesh} needs={p.nx_needs} "
                      f"vs 2x: max|df|={df:.1e} max|deta|={de:.1e} {time.time() - t:.1f}s", flush=True)

    if part == "random":  # 40 random beams across the documented ranges (seed 2026)
        rng = np.random.default_rng(2026)
        names = list(MAT)
        for i in range(40):
            L = rng.uniform(0.1, 2.0)
            tt, tb = np.exp(rng.uniform(np.log(2e-4), np.log(5e-3), 2))
            c = np.exp(rng.uniform(np.log(3e-3), np.log(0.06)))
            E = np.exp(rng.uniform(np.log(5e6), np.log(500e6))); g = rng.uniform(0.25, 0.45)
            rho = rng.uniform(30, 300); eta = rng.uniform(0, 0.5)
            n = int(rng.integers(1, 13)); top, bot = rng.choice(names, 2)
            b = make(f"r{i}", (L, top, tt, (E, g * E, 0.3, rho, eta), c, bot, tb))
            mesh = mr.default_mesh("q9", n, b, SS)
            ef, ee, dt, s = errors(b, n, mesh)
            print(f"r{i} L={L:.2f} {top} {tt * 1e3:.2f} / E={E / 1e6:.0f}MPa c={c * 1e3:.1f} / {bot} "
                  f"{tb * 1e3:.2f} n={n} mesh={mesh} df={np.abs(ef).max():.1e} "
                  f"deta={np.abs(ee).max():.1e}", flush=True)
