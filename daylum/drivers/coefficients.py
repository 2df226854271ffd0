"""The annual study's job: daylight coefficients (or direct-sun factors) of sensor chunks.

``daylum.annual.trace`` drives the passes and the sun rays; each chunk is a task of the
runner protocol (``daylum.drivers.runner``) computed by ``daylum.trace.basis.basis_chunk``
under the basis sky, with the stage (``daylum.trace.basis.Stage``: the bins, the coarse bins
of the sun, or the sun directions) carried by the job.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from daylum.trace.basis import Stage, basis_chunk
from daylum.trace.settings import Settings


@dataclass(frozen=True)
class Coefficients:
    """Job: coefficient sums (len(idx), len(passes), 2, bins [+ sun bins]) float32 of rows
    (x y z dx dy dz) for the task's pass numbers; with ``stage.sun``, the rows' direct-sun
    factors (h, len(idx)) instead."""

    settings: Settings
    stage: Stage

    def __call__(self, worker, rows, idx, passes):

        idx = np.asarray(idx, dtype=np.int64)
        # basis_chunk reads rows at their indices; np.empty only touches those rows' pages
        full = np.empty((int(idx.max()) + 1, 6))
        full[idx] = rows
        return basis_chunk(worker.context(), full, idx, np.asarray(passes), self.settings,
                           self.stage)
