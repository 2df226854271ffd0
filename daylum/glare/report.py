"""A glare evaluation as text, and evalglare's check picture (sources coloured on grey)."""

from __future__ import annotations

import numpy as np

from daylum.core.units import RGB_Y_WEIGHTS, WHITE_EFFICACY
from daylum.glare.detection import Detection, find_sources
from daylum.glare.evaluate import GlareResult
from daylum.glare.field import Field
from daylum.picture import write_picture


def report_text(result: GlareResult, source: str, view: str, width: int, height: int) -> str:
    """The report `daylum glare` prints: indices, illuminances, then one line per source."""
    r = result
    corr = "with" if r.low_light else "without"
    lines = [
        f"picture  {source}  ({width} x {height})",
        f"view     {view}",
        f"DGP      {r.dgp:.3f}   ({corr} the low-light correction below 1000 lux)",
        f"DGI      {r.dgi:.2f}",
        f"UGR      {r.ugr:.2f}",
        f"VCP      {r.vcp:.1f}",
        f"CGI      {r.cgi:.2f}",
        f"Ev       {r.ev:.1f} lux   (direct from the glare sources: {r.ev_direct:.1f} lux)",
        f"Lb       {r.background:.1f} cd/m2 background   La {r.average_luminance:.1f} cd/m2 "
        "average of the field",
        f"sources  {len(r.sources)}   (threshold {r.threshold:.0f} cd/m2)",
    ]
    if r.sources:
        lines.append(
            "    #  pixels        x        y    dir_x    dir_y    dir_z    omega_sr"
            "      L_cd/m2       P   sigma     tau"
        )
        for i, s in enumerate(r.sources, 1):
            src = s.source
            dx, dy, dz = src.direction
            lines.append(
                f"{i:5d} {src.pixels:7d} {src.x:8.1f} {src.y:8.1f} {dx:8.4f} {dy:8.4f} "
                f"{dz:8.4f} {src.omega:11.6f} {src.luminance:12.1f} {s.position_index:7.3f} "
                f"{s.sigma:7.2f} {s.tau:7.2f}"
            )
        lines.append("    (x, y: pixels from the left and from the top; sigma, tau: degrees "
                     "from the line of sight and from up)")
    return "\n".join(lines) + "\n"


#: Source colours of the check picture (cycled), as RGB fractions of the pixel's luminance.
_COLOURS = np.array(
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 1.0, 0.0], [1.0, 0.0, 1.0],
     [0.0, 1.0, 1.0]]
)


def check_picture(path, field: Field, detection: Detection, view) -> None:
    """Write a picture of the field in grey with each glare source in a colour of the same
    luminance (evalglare -c)."""

    _, labels, _ = find_sources(field, detection)
    grey = field.luminance / WHITE_EFFICACY
    rgb = np.repeat(grey[..., None], 3, axis=2)
    src = labels > 0
    colour = _COLOURS[(labels[src] - 1) % len(_COLOURS)]
    colour = colour / (colour @ RGB_Y_WEIGHTS)[:, None]
    rgb[src] = colour * grey[src][:, None]
    opts = view.options()
    opts = opts if opts.startswith("-vt") else f"-vt{view.type} {opts}".strip()
    write_picture(path, rgb.astype(np.float32), view=opts, header=["daylum glare check picture"])
