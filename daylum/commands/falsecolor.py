"""``daylum falsecolor``: falsecolour maps of sensor values over the scene, or of a picture."""

from __future__ import annotations

import argparse

HELP = "falsecolour maps over the geometry (pyvista), or of an HDR picture"
DESCRIPTION = """\
Draw falsecolour pictures, in two ways.

Sensor grid over the scene (a plan or a 3-D view):
  daylum falsecolor SCENE.rad --points GRID.pts --values RESULTS -o map.png
RESULTS is what 'daylum grid' wrote: one lux value per line (give --points), or the
'--format tsv' table (which carries the points; lux_stderr is read too). The values are
drawn as a coloured surface interpolated between the sensors (Delaunay triangles in the
plane of the grid), with contour lines and a legend. The scene is cut by a horizontal plane
--cut metres above the grid (default 0.7) so that the plan reads: walls below the cut are
drawn grey (translucent in --view 3d), the cut itself as dark section lines, windows
(glass, trans, illum, dielectric materials) in blue. Daylight factor results (a 'df' column
or '# quantity: daylight_factor') get a legend in %.

Per-sensor annual metrics (the results folder of 'daylum annual'):
  daylum falsecolor SCENE.rad --values RESULTS/sensors.tsv --metric DA300 -o da.png
draws any column of sensors.tsv (DA300, cDA300, 'UDI>3000', ASE1000_hours, EN300, ...);
shares of hours get a 0-100 % legend.

Picture, like Radiance's falsecolor:
  daylum falsecolor view.hdr -o fc.png
Luminance per pixel = -m (179) * (0.265 R + 0.670 G + 0.065 B), cd/m2, exposure undone.

The scale follows Radiance's falsecolor: -s is the value at the top of the legend ('auto':
a round number above the largest value), -n the number of legend steps, -log N a log scale
over N decades below the top; --bands draws flat colour bands (isolux bands) instead of
continuous colours; contour lines at the legend steps (-cl) or at chosen values
(--contours 100,300,500).
"""


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("inputs", nargs="+", metavar="FILE",
                   help="scene files (.rad), or one picture (.hdr/.pic)")
    p.add_argument("--points", metavar="GRID.pts", help="sensor points x y z dx dy dz per line")
    p.add_argument("--values", metavar="RESULTS",
                   help="results of 'daylum grid' (one value per line, or --format tsv)")
    p.add_argument("-o", "--output", metavar="FILE.png", help="picture to write (PNG)")
    p.add_argument("-s", "--scale", default="auto",
                   help="value at the top of the legend, or 'auto' (default)")
    p.add_argument("-n", "--steps", type=int, default=None,
                   help="legend steps (default: 8, or round steps of an automatic scale)")
    p.add_argument("-log", "--log", type=float, default=0.0, metavar="DECADES",
                   help="log scale over DECADES below the top (default 0: linear)")
    p.add_argument("-cb", "--bands", action="store_true",
                   help="flat colour bands, one per step, instead of continuous colours")
    p.add_argument("-cl", "--contour-steps", action="store_true",
                   help="contour lines at the legend steps")
    p.add_argument("--contours", metavar="V1,V2,...",
                   help="contour lines at these values ('none' for none); maps default to "
                        "the legend steps")
    p.add_argument("-pal", "--palette", default="viridis",
                   help="colour palette: viridis (default), cividis, magma, inferno, plasma "
                        "(matplotlib's perceptual maps), spectral (the violet-to-red scale of "
                        "Radiance's falsecolor), heat, grey")
    p.add_argument("-l", "--label", default="", help="legend title (default from the unit)")
    p.add_argument("-m", "--multiplier", type=float, default=179.0,
                   help="pictures: luminous efficacy, lm/W (default 179)")
    p.add_argument("--view", choices=("plan", "3d"), default="plan",
                   help="maps: plan (from above, default) or 3d (from a corner)")
    p.add_argument("--cut", type=float, default=0.7,
                   help="maps: height of the section plane above the grid, m (default 0.7)")
    p.add_argument("--azimuth", type=float, default=-35.0, help="3d view azimuth, degrees")
    p.add_argument("--elevation", type=float, default=35.0, help="3d view elevation, degrees")
    p.add_argument("--size", default="1200x900", metavar="WxH",
                   help="maps: picture size in pixels (default 1200x900)")
    p.add_argument("--title", default="", help="maps: title at the top left")
    p.add_argument("--show-points", action="store_true", help="maps: a dot at each sensor")
    p.add_argument("--no-scene", action="store_true",
                   help="maps: draw only the sensor surface (scene files are not read)")
    p.add_argument("--df", action="store_true",
                   help="the values are daylight factors in percent")
    p.add_argument("--metric", metavar="COLUMN",
                   help="annual results: the column of RESULTS/sensors.tsv to draw (DA300, "
                        "cDA300, UDI100-3000, ASE1000_hours, EN300, ...); --values takes "
                        "the sensors.tsv or its folder")
    p.add_argument("--interactive", action="store_true",
                   help="maps: open a window to turn the view (needs a display)")


def _size(text: str) -> tuple[int, int]:
    from daylum.errors import UsageError

    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise UsageError(f"--size must look like 1200x900, got {text!r}") from None
    if not (16 <= w <= 8192 and 16 <= h <= 8192):
        raise UsageError(f"--size {text}: width and height must be 16..8192 pixels")
    return w, h


def _levels(text: str | None) -> tuple[float, ...] | None:
    from daylum.errors import UsageError

    if text is None:
        return None
    if text.strip().lower() == "none":
        return ()
    try:
        return tuple(sorted(float(v) for v in text.replace(" ", "").split(",") if v))
    except ValueError:
        raise UsageError(f"--contours must be numbers separated by commas, got {text!r}") \
            from None


def _scale(args, values, unit: str):
    from daylum.errors import UsageError
    from daylum.viz.palette import Scale, auto_scale

    kw = dict(decades=args.log, banded=args.bands, palette=args.palette,
              unit=unit, label=args.label)
    if str(args.scale).lower() == "auto":
        return auto_scale(values, steps=args.steps, **kw)
    try:
        top = float(args.scale)
    except ValueError:
        raise UsageError(f"-s must be a number or 'auto', got {args.scale!r}") from None
    return Scale(top=top, steps=args.steps or 8, **kw)


def _legend(scale) -> str:
    """The legend for programs (a PNG text chunk): 'quantity bottom..top unit, scale'."""
    from daylum.viz.palette import format_level

    kind = f"log {scale.decades:g} decades" if scale.log else "linear"
    return (f"{scale.title()}: {format_level(scale.bottom)}..{format_level(scale.top)}"
            f"{'+' if scale.over else ''} {scale.unit}, {kind}, {scale.steps} steps, palette "
            f"{scale.palette}")


def is_picture(path: str) -> bool:
    """True if the file is named or starts like a Radiance picture."""
    if path.lower().endswith((".hdr", ".pic", ".rgbe", ".xyze")):
        return True
    try:
        with open(path, "rb") as f:
            head = f.read(4096)
    except OSError:
        return False
    return head.startswith(b"#?") and b"FORMAT=32-bit_rle_" in head


def run(args) -> int:
    from daylum.errors import UsageError

    if not args.output and not args.interactive:
        raise UsageError("give -o FILE.png (or --interactive)")
    from daylum.fileio import check_output

    check_output(args.output)
    if args.output not in (None, "-") and not args.output.lower().endswith(".png"):
        raise UsageError(f"-o {args.output}: falsecolour pictures are written as PNG")
    if len(args.inputs) == 1 and is_picture(args.inputs[0]):
        return _run_picture(args)
    return _run_map(args)


def _run_picture(args) -> int:
    from daylum.errors import UsageError
    from daylum.picture import read_picture
    from daylum.viz.picture_map import picture_luminance, render_picture_map
    from daylum.viz.png import write_png

    if args.values or args.points:
        raise UsageError("--points/--values are for maps over a scene, not for a picture")
    if args.interactive:
        raise UsageError("--interactive is for maps over a scene")
    pic = read_picture(args.inputs[0])
    lum = picture_luminance(pic.rgb, pic.exposure, args.multiplier)
    scale = _scale(args, lum, "cd/m2")
    contours = _levels(args.contours)
    if contours is None:
        contours = tuple(scale.levels()[1:-1]) if args.contour_steps else ()
    img = render_picture_map(lum, scale, contours=contours)
    write_png(args.output, img, text={"Software": "daylum falsecolor",
                                      "Source": args.inputs[0], "Legend": _legend(scale)})
    return 0


def _run_map(args) -> int:
    from daylum.errors import UsageError
    from daylum.results.gridvalues import load_grid
    from daylum.viz.plan_map import MapStyle, render_map
    from daylum.viz.png import write_png

    if not args.values:
        raise UsageError("give --values RESULTS (and --points GRID.pts unless RESULTS is a "
                         "tsv with the points)")
    if args.metric:  # per-sensor annual metrics (daylum.annual.output)
        from daylum.annual.output import metric_grid

        grid, unit = metric_grid(args.values, args.metric)
    else:
        from daylum.annual.output import is_sensors_table

        if is_sensors_table(args.values):
            raise UsageError(f"{args.values} holds annual metrics: choose the column to draw "
                             "with --metric (DA300, cDA300, UDI100-3000, ASE1000_hours, ...)")
        grid = load_grid(args.values, args.points,
                         quantity="daylight_factor" if args.df else None)
        unit = grid.unit
    if grid.points is None:
        raise UsageError(f"{args.values} has no sensor positions: give --points GRID.pts")
    mesh = None
    if not args.no_scene:
        from daylum.viz.scene_mesh import load_scene_mesh

        mesh = load_scene_mesh(args.inputs)
    if args.metric and unit == "%" and str(args.scale).lower() == "auto":
        args.scale = 100  # shares of hours: the whole 0-100 % range
        args.steps = args.steps or 10
    if args.metric and not args.label:
        args.label = f"{args.metric} ({unit})" if unit else args.metric
    scale = _scale(args, grid.values, unit)
    contours = _levels(args.contours)
    if contours is None:
        contours = tuple(scale.levels()[1:-1])
    style = MapStyle(view=args.view, size=_size(args.size), contours=contours, cut=args.cut,
                     azimuth=args.azimuth, elevation=args.elevation,
                     show_points=args.show_points, title=args.title)
    img = render_map(grid, scale, style, mesh, interactive=args.interactive)
    if args.output:
        write_png(args.output, img, text={"Software": "daylum falsecolor",
                                          "Source": args.values, "Legend": _legend(scale)})
    return 0
