"""Material family codes: the kind of each row of the material table.

Each code belongs to one family (``daylum.materials.families``); a new family takes the next
free code here.
"""

VOID = 0        # invisible: rays pass straight through (void surfaces, void illum alternates)
WARD = 1        # plastic, metal, trans, plastic2, metal2, trans2
MIRROR = 2
GLASS = 3
DIELECTRIC = 4  # dielectric, interface
ANTIMATTER = 5
LIGHT = 6
SPOT = 7
GLOW = 8
ILLUM = 9
MIXTURE = 10    # a mixture of materials: resolved per lane before shading (materials.resolve)
FUNC = 11       # plasfunc, metfunc, transfunc, *data, BRTDfunc (materials.funcmat)
PRISM = 12      # prism1, prism2, direct1: light redirection (materials.prism)
MIST = 13       # mist: boundary of a participating medium, rays pass (materials.mist)
