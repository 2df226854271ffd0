"""``daylum glare``: DGP, DGI, UGR, VCP, CGI and glare sources of a fisheye view, as evalglare."""

from __future__ import annotations

import argparse

from daylum.commands.options import VIEW_OPTS, add_view_options

HELP = "glare of a fisheye view (DGP, DGI, UGR, VCP, CGI, sources), like evalglare"
DESCRIPTION = """\
Evaluate glare from a fisheye picture as evalglare (J. Wienold) does: the vertical
illuminance Ev at the eye, the glare sources (pixels brighter than a threshold, grouped by
angular distance, the brightest peaks such as the sun disc split into sources of their own),
each source's solid angle, luminance and Guth position index, and the indices

  DGP  daylight glare probability (Wienold and Christoffersen 2006), with the low-light
       correction below 1,000 lux (-C l- turns it off, as evalglare >= 2.14 has it by default)
  DGI  daylight glare index       UGR  unified glare rating (CIE 117)
  VCP  visual comfort probability CGI  CIE glare index

  daylum glare view.hdr
  daylum glare view.hdr --format json -b 5 -t 500 420 0.4
  daylum glare office.rad -vp 2 1.2 1.2 -vd 0 -1 0 --size 1000 --picture view.hdr

The picture must be a -vta or -vth fisheye with VIEW= in its header (from 'daylum image' or
rpict); view options given on the command line replace the header's view. With scene files
instead of a picture, daylum renders the fisheye itself (-vta, 180 degrees, --size pixels
square, with the tracer of 'daylum image') from the view options given (-vp, -vd, -vu, -vf,
or --view "OPTIONS") and evaluates it.

Source detection, with evalglare's option names:
  -b T      threshold: T cd/m2 if T > 100 (default 2000), else T times the task luminance
            (-t) or the average luminance of the picture (default 5 with -t)
  -r A      search angle in radians (default 0.2): pixels closer than A/2 join one source
  -y / -x   peak extraction on (default) / off;  -Y L  its luminance (default 50000 cd/m2)
  -t X Y A  task area: pixel column X from the left, row Y from the bottom (as evalglare),
            cone of full angle A radians
  -q N      background luminance: 0 (Ev - Ed)/pi (CIE, default), 1 mean of the non-source
            pixels, 2 Ev/pi
  -c FILE   write a check picture: the glare sources coloured on a grey picture

Formulas and their sources: docs/glare.md.
"""

def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("inputs", nargs="+", metavar="VIEW.hdr | SCENE.rad",
                   help="a fisheye picture, or scene files to render the fisheye from")
    add_view_options(p)
    p.add_argument("--view", metavar="OPTIONS", default=None,
                   help='view options as one string, e.g. "-vp 2 1 1.2 -vd 0 -1 0"')
    p.add_argument("-b", type=float, default=None, metavar="T", dest="threshold",
                   help="glare source threshold: cd/m2 above 100 (default 2000), else a "
                        "factor of the task or average luminance")
    p.add_argument("-r", type=float, default=0.2, metavar="A", dest="search_angle",
                   help="search angle, radians (0.2)")
    p.add_argument("-y", action="store_true", dest="peaks_on", help="peak extraction (default)")
    p.add_argument("-x", action="store_true", dest="peaks_off", help="no peak extraction")
    p.add_argument("-Y", type=float, default=50000.0, metavar="L", dest="peak",
                   help="peak extraction luminance, cd/m2 (50000)")
    p.add_argument("-t", type=float, nargs=3, default=None, metavar=("X", "Y", "A"),
                   dest="task", help="task area: pixel X, Y (from the bottom), angle rad")
    p.add_argument("-q", type=int, choices=(0, 1, 2), default=0, dest="background",
                   help="background luminance: 0 (Ev-Ed)/pi, 1 mean, 2 Ev/pi")
    p.add_argument("-C", choices=("l+", "l-", "0"), default="l+", dest="correction",
                   help="DGP low-light correction: l+ on (default), l- or 0 off")
    p.add_argument("-c", metavar="CHECK.hdr", dest="check", default=None,
                   help="write a picture with the glare sources coloured")
    p.add_argument("--format", choices=("text", "json"), default="text",
                   help="output: a report (default) or JSON")
    p.add_argument("-o", "--output", metavar="FILE", default=None,
                   help="write the result to FILE (atomically) instead of standard output")
    g = p.add_argument_group("rendering (scene files given)")
    g.add_argument("--size", type=int, default=1000, metavar="N",
                   help="fisheye size in pixels, N x N (1000)")
    g.add_argument("--picture", metavar="VIEW.hdr", default=None,
                   help="also keep the rendered fisheye in this file")
    g.add_argument("--pixel-rays", "--aa", type=int, default=None, metavar="N", dest="aa",
                   help="N x N jittered rays per pixel (default 2), as daylum image")
    from daylum.commands.options import add_tracing_options

    add_tracing_options(
        p, samples_help="paths per pixel when rendering (default 16), shared between the N x N "
                        "rays",
        target_help="relative standard error of pixel luminance to reach when rendering "
                    "(default: none, just --samples)",
        cache_help="irradiance cache when rendering (default: on, as daylum image; off traces "
                   "every path in full)")


def _is_picture(path: str) -> bool:
    try:
        with open(path, "rb") as f:
            return f.read(2) == b"#?"
    except OSError:
        return False


def _view_items(args) -> list[tuple[str, list[str]]]:
    items = list(args.view_ops)
    if args.view:
        import shlex

        from daylum.errors import UsageError

        toks, i = shlex.split(args.view), 0
        counts = VIEW_OPTS
        while i < len(toks):
            opt = toks[i]
            n = 0 if opt.startswith("-vt") and len(opt) == 4 else counts.get(opt)
            if n is None or i + n >= len(toks) + (n == 0):
                raise UsageError(f"--view: unknown or incomplete view option {opt!r}")
            items.append((opt, toks[i + 1 : i + 1 + n]))
            i += 1 + n
    return items


def _render(args, items):
    import sys

    import daylum
    from daylum.drivers.image import render
    from daylum.trace.view import View, view_from_args

    base = View(type="a", vh=180.0, vv=180.0)
    view = view_from_args(items, base)
    from daylum.commands.options import tracing_settings

    scene = daylum.load(*args.inputs, allow_exec=args.allow_exec)
    settings = tracing_settings(args)
    result = render(scene, view, args.size, args.size, aa=args.aa or 2,
                    progress=sys.stderr.isatty(), **settings)
    return view, result.rgb


def run(args: argparse.Namespace) -> int:
    import json
    import os
    import sys

    from daylum.errors import UsageError

    if args.peaks_on and args.peaks_off:
        raise UsageError("-y and -x contradict each other")
    if args.search_angle <= 0:
        raise UsageError("-r must be positive")
    if args.size < 16:
        raise UsageError("--size must be at least 16 pixels")
    for out in (args.output, args.check, args.picture):
        if out and not os.path.isdir(os.path.dirname(os.path.abspath(out))):
            raise UsageError(f"folder of the output file {out} does not exist")

    from daylum.glare import Detection, evaluate, field_of, fisheye_view
    from daylum.glare.field import require_fisheye
    from daylum.glare.report import check_picture, report_text
    from daylum.trace.view import view_from_args

    items = _view_items(args)
    picture_mode = len(args.inputs) == 1 and _is_picture(args.inputs[0])
    if picture_mode:
        from daylum.picture import read_picture

        source = args.inputs[0]
        pic = read_picture(source)
        if items:
            view = require_fisheye(view_from_args(items, _header_view(pic.view)), source)
        else:
            view = fisheye_view(pic.view, source)
        if abs(pic.pixel_aspect - 1.0) > 0.01:
            raise UsageError(f"{source}: pixel aspect {pic.pixel_aspect:g}; square pixels needed")
        rgb = pic.original()
    else:
        for f in args.inputs:
            if not _is_file(f):
                raise UsageError(f"no such file: {f}")
        if not any(opt in ("-vp", "-vf") for opt, _ in items):
            raise UsageError("give the view point to render the fisheye from (-vp X Y Z and "
                             "-vd DX DY DZ, or -vf FILE)")
        types = [opt[3] for opt, _ in items if opt.startswith("-vt")]
        if types and types[-1] not in "ah":
            raise UsageError(f"-vt{types[-1]}: a glare evaluation needs a fisheye view "
                             "(-vta, the default, or -vth)")
        view, rgb = _render(args, items)
        view = require_fisheye(view, "the view")
        source = " ".join(args.inputs)
        if args.picture:
            from daylum.picture import write_picture

            write_picture(args.picture, rgb, view=_view_options(view),
                          header=["daylum glare " + " ".join(sys.argv[2:])])
    field = field_of(view, rgb)
    task = None
    if args.task is not None:
        x, y, a = args.task
        if not (0 <= x < field.width and 0 <= y < field.height) or a <= 0:
            raise UsageError("-t: task position outside the picture (or angle not positive)")
        task = (x + 0.5, field.height - 1 - y + 0.5, a)
    threshold = args.threshold
    if threshold is None:
        threshold = 5.0 if task is not None else 2000.0
    if threshold <= 0:
        raise UsageError("-b must be positive")
    det = Detection(threshold=threshold, search_angle=args.search_angle,
                    peak=None if args.peaks_off else args.peak, task=task)
    result = evaluate(field, det, background=("cie", "mean", "ev")[args.background],
                      low_light=args.correction == "l+")
    if args.check:
        check_picture(args.check, field, det, view)
    if args.format == "json":
        doc = {"input": source, "view": _view_options(view),
               "size": [field.width, field.height], **result.as_dict()}
        text = json.dumps(doc, indent=2) + "\n"
    else:
        text = report_text(result, source, _view_options(view), field.width, field.height)
    if args.output:
        from daylum.fileio import atomic_write

        atomic_write(args.output, text.encode())
    else:
        sys.stdout.write(text)
    return 0


def _is_file(path: str) -> bool:
    import os

    return os.path.isfile(path)


def _header_view(text: str):
    from daylum.trace.view import View, parse_view_line

    return parse_view_line(text) if text.strip() else View()


def _view_options(view) -> str:
    opts = view.options()
    return opts if opts.startswith("-vt") else f"-vt{view.type} {opts}".strip()
