"""A Klems (LBNL/Klems Full) BSDF XML file written from given matrices, for tests.

``write_klems(path, blocks)``: blocks maps "Transmission Front", "Reflection Back"... to a
(145, 145) matrix in the file's row/column order (the order of the ScatteringData text).
Also the basis itself: patch centres and projected solid angles.
"""

from __future__ import annotations

import numpy as np

RINGS = [(0, 5, 1), (5, 15, 8), (15, 25, 16), (25, 35, 20), (35, 45, 24), (45, 55, 24),
         (55, 65, 24), (65, 75, 16), (75, 90, 12)]
N = sum(r[2] for r in RINGS)


def patch_centres() -> np.ndarray:
    """Unit vectors (145, 3) of the patch centres (upper hemisphere, azimuth k * 360 / n)."""
    out = []
    for lo, hi, n in RINGS:
        t = np.radians(0.0 if lo == 0 else 0.5 * (lo + hi))
        for k in range(n):
            p = 2 * np.pi * k / n
            out.append([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)])
    return np.array(out)


def projected_solid_angles() -> np.ndarray:
    """Projected solid angle (145,) of each patch: pi (sin^2 hi - sin^2 lo) / n."""
    return np.concatenate([np.full(n, np.pi * (np.sin(np.radians(hi)) ** 2
                                               - np.sin(np.radians(lo)) ** 2) / n)
                           for lo, hi, n in RINGS])


def write_klems(path, blocks: dict) -> None:
    basis = "".join(
        f"<AngleBasisBlock><Theta>{0.5 * (lo + hi) if lo else 0}</Theta><nPhis>{n}</nPhis>"
        f"<ThetaBounds><LowerTheta>{lo}</LowerTheta><UpperTheta>{hi}</UpperTheta>"
        "</ThetaBounds></AngleBasisBlock>\n" for lo, hi, n in RINGS)
    data = "".join(
        "<WavelengthDataBlock>"
        f"<WavelengthDataDirection>{name}</WavelengthDataDirection>"
        "<ColumnAngleBasis>LBNL/Klems Full</ColumnAngleBasis>"
        "<RowAngleBasis>LBNL/Klems Full</RowAngleBasis>"
        f"<ScatteringDataType>BTDF</ScatteringDataType><ScatteringData>\n"
        + "\n".join(" ".join(f"{v:.6g}" for v in row) for row in np.asarray(m))
        + "\n</ScatteringData></WavelengthDataBlock>\n" for name, m in blocks.items())
    path.write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<WindowElement xmlns="http://windows.lbl.gov">\n'
        "<WindowElementType>System</WindowElementType><FileType>BSDF</FileType>\n"
        "<Optical><Layer><Material><Name>test</Name></Material><DataDefinition>"
        "<IncidentDataStructure>Columns</IncidentDataStructure>\n"
        f"<AngleBasis><AngleBasisName>LBNL/Klems Full</AngleBasisName>\n{basis}</AngleBasis>"
        "</DataDefinition>\n<WavelengthData><LayerNumber>System</LayerNumber>"
        '<Wavelength unit="Integral">Visible</Wavelength>\n'
        f"{data}</WavelengthData></Layer></Optical></WindowElement>\n")
