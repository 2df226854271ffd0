"""``daylum image``: render an HDR picture of a scene from a Radiance view, as rpict does."""

from __future__ import annotations

import argparse

from daylum.commands.options import add_view_options

HELP = "render an HDR picture (Radiance RGBE) of a scene from a view, like rpict"
DESCRIPTION = """\
Render a picture of the scene as Radiance's rpict does, with the same tracer and light rules
as 'daylum grid'. The output is a Radiance RGBE picture (.hdr/.pic) in W/sr/m2 per RGB
channel (luminance cd/m2 = 179 * (0.265 R + 0.670 G + 0.065 B)), readable by every Radiance
tool (getinfo, pvalue, pfilt, falsecolor, evalglare) and by 'daylum falsecolor'.

  daylum image office.rad sky.rad -vf office.vf -x 1024 -y 1024 -o office.hdr --png office.png

View options are Radiance's, applied in the order given (later ones win):
  -vtv perspective (default)   -vtl parallel         -vta angular fisheye
  -vth hemispherical fisheye   -vtc cylindrical panorama  -vts planisphere (stereographic)
  -vp X Y Z view point          -vd DX DY DZ view direction   -vu DX DY DZ up (0 0 1)
  -vh DEG -vv DEG view angles (world units for -vtl)   -vs -vl shift and lift (image sizes)
  -vo D -va D fore and aft clipping distances   -vf FILE a view file (rvu 'view' line, or a
  picture whose VIEW= header is used)
-x and -y are the maximum size (default 512 x 512); with -pa 1 (default) one of them is
reduced so that pixels are square for the view's aspect, exactly as rpict does; -pa 0 keeps
both and records the pixel aspect in the header.

Noise: every pixel gets --pixel-rays N x N jittered rays (default 2 x 2, which also anti-aliases
edges), each traced with --samples/(N*N) paths; --target-error E traces noisy pixels
again (doubling their paths each round) until the standard error of their luminance is
below E times the luminance (e.g. 0.02), or their rays reach --max-samples paths, or
--time-limit seconds have passed. The same --seed gives the same picture on any number of
--workers (default: every core).

-i renders irradiance instead of radiance: each pixel holds the irradiance (W/m2) on the
surface seen through it, on the side facing the viewer (illuminance lux = 179 * (0.265 R +
0.670 G + 0.065 B)), as rpict -i does.

Interreflection: paths end at the first plain diffuse surface they meet, where the direct
light is sampled and the rest is interpolated from an irradiance cache (records traced with
full paths where the view's rays land, as rpict's ambient cache; --cache-accuracy like
-aa). --cache off traces every path in full (slower, no interpolation). See docs/image.md.

--png FILE also writes a tone-mapped 8-bit preview (log-average luminance to mid grey,
Reinhard compression, sRGB; see docs/image.md); with --denoise that preview is made from a
denoised copy (Intel Open Image Denoise): the HDR picture, and all that is measured on it,
stays as traced. --exposure M multiplies the stored values
and records EXPOSURE=M in the header, as pfilt -e does (tools divide it out again).
"""

def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenes", nargs="+", metavar="SCENE.rad", help="scene files, in order")
    p.add_argument(
        "-o", "--output", required=True, metavar="VIEW.hdr", help="picture to write (Radiance RGBE)"
    )
    add_view_options(p)
    p.add_argument("-x", type=int, default=512, help="maximum width in pixels (512)")
    p.add_argument("-y", type=int, default=512, help="maximum height in pixels (512)")
    p.add_argument(
        "-pa",
        type=float,
        default=1.0,
        metavar="ASPECT",
        help="pixel aspect height/width (1); 0 keeps -x and -y as given",
    )
    p.add_argument(
        "-i",
        action="store_true",
        dest="irradiance",
        help="irradiance picture (W/m2 on the surfaces seen)",
    )
    from daylum.commands.options import add_tracing_options

    p.add_argument("--pixel-rays", "--aa", type=int, default=2, metavar="N", dest="aa",
                   help="N x N jittered rays per pixel (default 2; --aa is its old name, not "
                        "Radiance's -aa: that is --cache-accuracy)")
    p.add_argument(
        "--max-samples", type=int, default=None, help="paths per ray at most, with --target-error"
    )
    add_tracing_options(
        p, samples_help="paths per pixel (default 16), shared between the N x N rays",
        target_help="relative standard error of pixel luminance to reach (e.g. 0.02; default "
                    "none)",
        cache_help="irradiance cache for the interreflected light (default: on; off traces "
                   "every path in full)")
    p.add_argument(
        "--exposure",
        type=float,
        default=None,
        help="multiply stored values, write EXPOSURE= (like pfilt -e)",
    )
    p.add_argument("--png", metavar="FILE.png", help="also write a tone-mapped PNG")
    p.add_argument("--denoise", action="store_true",
                   help="denoise the PNG preview (Intel Open Image Denoise, the 'denoise' "
                        "extra); the HDR picture is written as traced")


def _view_line(view) -> str:
    """The VIEW= value: the type always first (as rpict writes it), then what differs."""
    opts = view.options()
    return opts if opts.startswith("-vt") else f"-vt{view.type} {opts}".strip()


def run(args: argparse.Namespace) -> int:
    import sys

    from daylum.drivers.image import render
    from daylum.errors import UsageError
    from daylum.picture import write_picture
    from daylum.picture.png import write_png
    from daylum.trace.view import resolution, view_from_args

    if args.aa < 1:
        raise UsageError("--pixel-rays must be at least 1")
    if args.exposure is not None and args.exposure <= 0:
        raise UsageError("--exposure must be positive")
    if args.denoise:
        if not args.png:
            raise UsageError("--denoise applies to the PNG preview: give --png FILE.png too")
        from daylum.picture.denoise import available

        available()  # before tracing: say so now if pyoidn is missing

    from daylum.fileio import check_output

    for out in (args.output, args.png):
        check_output(out)
    view = view_from_args(args.view_ops)
    width, height, aspect = resolution(view, args.x, args.y, args.pa)

    import daylum

    scene = daylum.load(*args.scenes, allow_exec=args.allow_exec)
    from daylum.commands.options import tracing_settings
    from daylum.sky.checks import number_warnings

    for w in number_warnings(scene):  # what 'daylum check' warns of and changes the numbers
        print(f"daylum image: warning: {w}", file=sys.stderr)
    settings = tracing_settings(args)
    settings.setdefault("samples", 16)
    if args.max_samples is not None:
        settings["max_samples"] = args.max_samples
    result = render(
        scene,
        view,
        width,
        height,
        irradiance=args.irradiance,
        aa=args.aa,
        progress=sys.stderr.isatty(),
        **settings,
    )
    rgb = result.rgb if args.exposure is None else result.rgb * args.exposure
    cmd = " ".join(["daylum image", *sys.argv[2:]]) if len(sys.argv) > 2 else "daylum image"
    write_picture(
        args.output,
        rgb,
        view=_view_line(view),
        exposure=args.exposure,
        pixel_aspect=aspect if abs(aspect - 1.0) > 0.005 else None,
        header=[cmd.replace("\n", " ")],
    )
    if args.png:
        if args.denoise:
            from daylum.picture.denoise import denoise

            write_png(args.png, denoise(result.rgb))
        else:
            write_png(args.png, result.rgb)
    return 0
