"""The closed test room of the stiff scale tests (scene text and sensors)."""

from __future__ import annotations

import numpy as np

PANEL = [(1.7, 1.7, 2.99), (1.7, 2.3, 2.99), (2.3, 2.3, 2.99), (2.3, 1.7, 2.99)]


def room(offset=(0.0, 0.0, 0.0), scale=1.0, rho=0.6):
    """A closed 4 x 4 x 3 m room (plastic rho) with a 0.6 m square light panel (radiance 200)
    under its ceiling, moved by ``offset`` after scaling by ``scale``; returns (scene text,
    sensors (10, 6): nine on a desk grid facing up, one on a wall facing into the room)."""
    o = np.asarray(offset, float)

    def P(v):
        return " ".join(f"{x:.17g}" for x in np.asarray(v, float) * scale + o)

    t = f"void plastic wall 0 0 5 {rho} {rho} {rho} 0 0\nvoid light lum 0 0 3 200 200 200\n"
    faces = {"floor": [(0, 0, 0), (0, 4, 0), (4, 4, 0), (4, 0, 0)],
             "ceil": [(0, 0, 3), (4, 0, 3), (4, 4, 3), (0, 4, 3)],
             "w0": [(0, 0, 0), (0, 0, 3), (0, 4, 3), (0, 4, 0)],
             "w1": [(4, 0, 0), (4, 4, 0), (4, 4, 3), (4, 0, 3)],
             "w2": [(0, 0, 0), (4, 0, 0), (4, 0, 3), (0, 0, 3)],
             "w3": [(0, 4, 0), (0, 4, 3), (4, 4, 3), (4, 4, 0)]}
    for k, v in faces.items():
        t += f"wall polygon {k} 0 0 12 " + " ".join(P(x) for x in v) + "\n"
    t += "lum polygon panel 0 0 12 " + " ".join(P(x) for x in PANEL) + "\n"
    S = np.array([[x, y, 0.8, 0, 0, 1] for x in (0.5, 2, 3.5) for y in (0.5, 2, 3.5)]
                 + [[2, 0.01, 1.5, 0, 1, 0]], float)
    S[:, :3] = S[:, :3] * scale + o
    return t, S
