"""10_furnace_rho08: the furnace of case 09 with wall reflectance 0.8."""

from __future__ import annotations

from .case09_furnace import furnace


def make():
    return furnace(0.8, "10_furnace_rho08")
