"""sandwich.modal.pair_modes: the optimal assignment (not a greedy one), and fem with fem."""

import numpy as np

import fem
from sandwich.modal import ModalSolution, SkinShapes, mac_matrix, pair_modes


class Prescribed(ModalSolution):
    """Modes with prescribed skin deflections (w_t = w_b = rows of ``W``)."""

    model = "test"

    def __init__(self, beam, W):
        self.beam, self.edges, self.W = beam, ("free", "free"), np.asarray(W, float)
        self.eigenvalues = np.arange(1.0, len(self.W) + 1)
        self.labels = ["flexural"] * len(self.W)
        self.discretization = {}

    def skin_shapes(self, x):
        n = np.arange(len(x))
        W = np.array([np.interp(n, np.linspace(0, len(x) - 1, w.size), w) for w in self.W])
        return SkinShapes(x, W, W, 0 * W, 0 * W)


def test_optimal_assignment_beats_greedy(beam_b):
    """MAC [[0.9, 0.8], [0.85, 0.1]] (approximately): taking pairs by
    decreasing MAC (greedy) takes (0, 0) first and is left with (1, 1); the
    optimal assignment pairs (0, 1) and (1, 0), of larger total MAC."""
    e = np.eye(3)
    a = [e[0], 0.75 * e[0] + np.sqrt(1 - 0.75 ** 2) * e[2]]
    b = [np.sqrt(0.9) * e[0] + np.sqrt(0.1) * e[1], np.sqrt(0.8) * e[0] - np.sqrt(0.2) * e[2]]
    first, second = Prescribed(beam_b, a), Prescribed(beam_b, b)
    mac = mac_matrix(np.array(a), np.array(b))
    assert np.unravel_index(np.argmax(mac), mac.shape) == (0, 0)  # greedy's first pair
    greedy_total = mac[0, 0] + mac[1, 1]
    optimal = pair_modes(first, second, n_points=3, components=("w_t",))
    assert [(p.i, p.j) for p in optimal] == [(0, 1), (1, 0)], optimal
    assert sum(p.mac for p in optimal) > greedy_total


def test_fem_pairs_with_fem_across_element_types(beam_b):
    """On the paper's mesh q4 puts the axial mode below the ninth flexural
    one; pairing by shape finds each mode of q9 in q4 regardless."""
    q9 = fem.solve(beam_b, ("free", "free"), 11, element="q9", nx=60, ny_skin=1, ny_core=4)
    q4 = fem.solve(beam_b, ("free", "free"), 11, element="q4", nx=150, ny_skin=1, ny_core=10)
    pairs = pair_modes(q9, q4, min_mac=0.9)
    k9 = [q9.kinds[p.i] for p in pairs]
    k4 = [q4.kinds[p.j] for p in pairs]
    assert len(pairs) >= 10 and k9 == k4
    axial = [p for p in pairs if q9.kinds[p.i] == "axial"][0]
    assert axial.i - 3 == 9 and axial.j - 3 == 8  # tenth in q9, ninth in q4


def test_orientation_signs_do_not_flip_on_ties():
    """An antisymmetric shape has equal and opposite largest samples; a rule based
    on the largest sample alone flips with round-off, this one does not."""
    import numpy as np

    from sandwich.modal import SkinShapes, orientation_signs

    x = np.linspace(0, 1, 11)
    w = np.cos(np.pi * x)[None, :]  # +1 at x = 0, -1 at x = 1
    for eps in (1e-15, -1e-15):
        wt = w.copy()
        wt[0, -1] *= 1 + eps
        zero = np.zeros_like(wt)
        s = SkinShapes(x, wt, wt, zero, zero)
        assert orientation_signs(s)[0] == 1.0
        assert orientation_signs(SkinShapes(x, -wt, -wt, zero, zero))[0] == -1.0
