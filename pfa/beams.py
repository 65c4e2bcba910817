"""Sandwich beams (substructures S3, S5): mobility by modal superposition, Eqs. (13)-(19).

The modes come from :func:`hsapt.solve`: complex eigenvalues
``lambda_n = Omega_n^2 (1 + i eta_n)`` (rigid-body modes first, lambda = 0) and
shapes mass-normalised with the *unconjugated* transpose, ``x_n^T M x_n = 1``
with M the consistent mass matrix. For the complex symmetric pencil of a beam
with lossy layers this makes the receptance exactly

    (K - omega^2 M)^{-1} = sum_n x_n x_n^T / (lambda_n - omega^2),

and the mobility between the deflection of skin a at x_a and skin b at x_b

    chi_ab(omega) = i omega sum_n psi_n^a(x_a) psi_n^b(x_b) / (lambda_n - omega^2),

``psi_n^a`` the mode's deflection of skin a (``w_t`` or ``w_b``). There is no
separate modal mass: the paper's ``1/m`` in Eqs. (17) and (19) is absorbed in
the normalisation. A rigid-body mode contributes ``psi psi / (i omega)``, the
mobility of a free mass. The sum is truncated at the ``n_modes`` lowest
elastic modes (plus every rigid-body mode the edges admit): that truncation
is the only approximation against the full model of the same beam
(:mod:`pfa.full`).

The same sum serves every pair of ports, so ``A12 = A21^T`` and ``A11``,
``A22`` are symmetric: the beam is reciprocal.
"""

from __future__ import annotations

import contextlib
import os
import pickle
import signal
import warnings
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from sandwich.model import Beam
from sandwich.systems import BeamStage
from hsapt import HsaptSolution, solve

from .twoport import TwoPort

__all__ = ["beam_modes", "solve_beams", "PortModes", "port_modes", "modal_mobility",
           "beam_mobility"]


def beam_modes(beam: Beam, edges: tuple[str, str], n_modes: int,
               elements: int | None = None, degree: int | None = None) -> HsaptSolution:
    """The HSAPT modes of a beam (cached: beams are immutable). The cache's key is
    every argument in one form (``beam_modes(b, e, 60)`` and ``beam_modes(b, e, 60,
    None, None)`` once were two keys, and the Section 4 run solved the raft twice)."""
    return _beam_modes(beam, tuple(edges), int(n_modes), elements, degree)


@lru_cache(maxsize=128)
def _beam_modes(beam, edges, n_modes, elements, degree):
    """(``beam_modes``' cache; ``_beam_modes.cache_clear()`` empties it.)"""
    key = (beam, edges, n_modes, elements, degree)
    _SOLVED.add(key)
    ready = _READY.pop(key, None)
    return ready if ready is not None else solve(beam, edges, n_modes, elements=elements,
                                                 degree=degree)


#: Keys ``_beam_modes`` has solved (its cache's keys, but for evictions).
_SOLVED: set = set()
#: Solutions forked children of :func:`solve_beams` returned, until ``_beam_modes`` takes them.
_READY: dict = {}


def _key(beam, edges, n_modes, elements=None, degree=None) -> tuple:
    return (beam, tuple(edges), int(n_modes), elements, degree)


def solve_beams(requests, jobs: int = 1) -> None:
    """Solve the modes of several beams side by side, for :func:`beam_modes` to return.

    Parameters
    ----------
    requests : iterable of tuples
        ``(beam, edges, n_modes)`` or ``(beam, edges, n_modes, elements, degree)``,
        as :func:`beam_modes` takes them.
    jobs : int
        Processes, this one included. With ``jobs > 1`` on a system with
        ``os.fork``, the requests not yet solved are dealt round-robin, the
        first share solved here and each other one in a forked child (each
        :func:`hsapt.solve` holds the interpreter's lock: threads would not
        overlap them). A child ignores SIGINT (the terminal's Ctrl-C reaches the
        whole process group; this process decides) and dies on SIGTERM, which
        this process sends it when it is interrupted or fails; a child that
        fails returns nothing, and :func:`beam_modes` then solves that beam here
        (raising here what the child met). The warnings a child's solves issue
        are issued again here. Call it from a single-threaded process (a fork
        copies only the calling thread).

    The results are the same arrays to the last bit: the same code on the same
    inputs with the same single-threaded BLAS (forked processes share the
    parent's library state).
    """
    keys = list(dict.fromkeys(_key(*r) for r in requests))
    keys = [k for k in keys if k not in _SOLVED and k not in _READY]
    jobs = max(1, min(int(jobs), len(keys)))
    if jobs == 1 or not hasattr(os, "fork"):
        for k in keys:
            _beam_modes(*k)
        return
    shares = [keys[i::jobs] for i in range(jobs)]
    children = []   # (pid, read end)
    try:
        for share in shares[1:]:
            r, w = os.pipe()
            pid = os.fork()
            if pid == 0:  # the child: solve its share, send it, leave without cleanup
                os.close(r)
                _child(share, w)
            os.close(w)
            children.append((pid, r))
        for k in shares[0]:
            _beam_modes(*k)
        for i, (pid, r) in enumerate(children):
            with os.fdopen(r, "rb") as f:
                payload = f.read()
            children[i] = (pid, None)
            _, status = os.waitpid(pid, 0)
            if status == 0 and payload:
                for k, sol, caught in pickle.loads(payload):
                    for text, category, filename, lineno in caught:
                        warnings.warn_explicit(text, category, filename, lineno)
                    _READY[k] = sol
    finally:
        for pid, r in children:
            if r is not None:   # not reaped: interrupted, or this process failed
                with contextlib.suppress(OSError):   # (closed already by an interrupted read)
                    os.close(r)
                with contextlib.suppress(ProcessLookupError, ChildProcessError):
                    os.kill(pid, signal.SIGTERM)
                    os.waitpid(pid, 0)


def _child(share, w) -> None:
    """A forked child of :func:`solve_beams`: never returns."""
    status = 1
    try:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        out = []
        for k in share:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                sol = solve(k[0], k[1], k[2], elements=k[3], degree=k[4])
            # the warnings as plain values (a warning's own arguments need not pickle)
            out.append((k, sol, [(str(w.message), w.category, w.filename, w.lineno)
                                 for w in caught]))
        data = pickle.dumps(out, protocol=pickle.HIGHEST_PROTOCOL)
        with os.fdopen(w, "wb") as f:
            f.write(data)
        status = 0
    except BaseException:  # noqa: BLE001 - the parent solves the share itself
        pass
    finally:
        os._exit(status)


@dataclass(frozen=True)
class PortModes:
    """Eigenvalues and mode shapes at a beam's ports.

    Attributes
    ----------
    eigenvalues : ndarray (n,) complex [rad^2/s^2]
    inputs : ndarray (n, p)
        Deflection of every mode at the input ports (their skin).
    outputs : ndarray (n, q)
    """

    eigenvalues: np.ndarray
    inputs: np.ndarray
    outputs: np.ndarray


def port_modes(stage: BeamStage, n_modes: int, *, elements: int | None = None,
               degree: int | None = None) -> PortModes:
    """The modes of a beam stage sampled at its ports."""
    sol = beam_modes(stage.beam, tuple(stage.edges), n_modes, elements, degree)
    phi_in = sol.field(stage.inputs.field, np.asarray(stage.inputs.x))
    if stage.outputs is None:
        phi_out = np.zeros((sol.n_modes, 0), dtype=phi_in.dtype)
    else:
        phi_out = sol.field(stage.outputs.field, np.asarray(stage.outputs.x))
    return PortModes(sol.eigenvalues, phi_in, phi_out)


def modal_mobility(eigenvalues: np.ndarray, phi: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """``i omega sum_n phi_n phi_n^T / (lambda_n - omega^2)`` over ports, (F, P, P).

    ``phi`` is (n_modes, P), the modes at P ports. One matrix product over
    the modes for all frequencies: the products ``phi_n(a) phi_n(b)`` are
    formed once.
    """
    omega = np.asarray(omega, float)
    n, P = phi.shape
    pairs = (phi[:, :, None] * phi[:, None, :]).reshape(n, P * P)
    r = 1.0 / (eigenvalues[None, :] - (omega ** 2)[:, None])
    A = (r @ pairs).reshape(omega.size, P, P)
    A *= (1j * omega)[:, None, None]
    return A


def beam_mobility(stage: BeamStage, n_modes: int, omega: np.ndarray, *,
                  elements: int | None = None, degree: int | None = None) -> TwoPort:
    """The two-port mobility of a beam stage (Eqs. 13-16, 18) from its first
    ``n_modes`` elastic modes and its rigid-body modes."""
    pm = port_modes(stage, n_modes, elements=elements, degree=degree)
    phi = np.concatenate([pm.inputs, pm.outputs], axis=1)
    return TwoPort.from_full(modal_mobility(pm.eigenvalues, phi, omega), pm.inputs.shape[1])
