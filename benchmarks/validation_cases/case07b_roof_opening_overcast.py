"""07b_roof_opening_overcast: the roof opening of case 07 under the CIE overcast sky."""

from __future__ import annotations

from .case07_roof_opening import Cover, roof_opening


def make():
    cover = Cover(title="Opening in a roof (black room) under the CIE overcast sky")
    return roof_opening("07b_roof_opening_overcast", cover, sky="overcast")
