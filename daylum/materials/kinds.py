"""Material family codes shared by the material table, the lights and the tracer."""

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

EMITTERS = (LIGHT, SPOT, GLOW, ILLUM)

#: material types whose reflectance is given by function or data files: a later issue
FUNCTION_TYPES = (
    "plasfunc", "metfunc", "transfunc", "BRTDfunc", "plasdata", "metdata", "transdata",
    "BSDF", "aBSDF", "ashik2", "mist", "direct2", "mixfunc",
    "mixdata", "mixpict", "mixtext", "clip",
)
