"""Significant deck motions of a shipped hull in the seas docs/hull.md tabulates (its "second hull" table).

    python tools/hull_motions.py [--hull workboat12]

For each sea: long-crested JONSWAP with DNV-RP-C205's gamma, the vessel at rest, 2 sigma of each dof from
``int |RAO(omega, beta)|^2 S(omega) d omega`` over 0.2-8 rad/s, the worst of head, bow-quartering and beam seas.
The coastal seas are :mod:`shiplanding_env.weather`'s wind seas over its ``COASTAL`` fetch at each Beaufort
force's lowest and highest wind; the codes' (Hs, Tp) are docs/hull.md's.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from shiplanding_env.hulls import HULLS
from shiplanding_env.rao import MOTION_DOFS, RaoTable
from shiplanding_env.spectra import dnv_gamma, jonswap
from shiplanding_env.weather import COASTAL, Weather, beaufort

CODE_SEAS = (("code 4, mean", 1.88, 8.8), ("code 4, steep", 2.5, 6.1), ("code 5, mean", 3.25, 9.7),
             ("code 5, steep", 4.0, 8.3), ("code 6, mean", 5.0, 12.4), ("code 6, steep", 6.0, 9.8))
HEADINGS_DEG = (180.0, 135.0, 90.0)


def significant(table: RaoTable, hs: float, tp: float) -> dict:
    """2 sigma of every dof of ``table`` in the sea (Hs, Tp), the worst of :data:`HEADINGS_DEG`."""
    omega = np.linspace(0.2, 8.0, 2000)
    spectrum = jonswap(omega, hs, tp, dnv_gamma(hs, tp))
    out = {}
    for dof in MOTION_DOFS:
        variances = [np.trapezoid(np.abs(table.evaluate(omega, math.radians(b), dofs=dof)[0]) ** 2 * spectrum, omega)
                     for b in HEADINGS_DEG]
        out[dof] = 2.0 * math.sqrt(max(variances))
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hull", choices=sorted(HULLS), default="workboat12")
    args = parser.parse_args(argv)
    table = RaoTable.load(hull=HULLS[args.hull].hull_id)
    seas = []
    for force in (4, 5, 6, 7):
        preset = beaufort(force, COASTAL)
        for u10 in preset.u10_range:
            weather = Weather(u10, 0.0, preset.fetch, preset.duration)
            seas.append((f"Beaufort {force} coastal, U10 {u10:.1f} m/s", weather.hs, weather.tp))
    print("| sea | Hs, Tp | Hs / lambda_p | heave | roll / pitch | surge / sway | yaw |")
    print("|---|---|---|---|---|---|---|")
    for name, hs, tp in (*seas, *CODE_SEAS):
        m = significant(table, hs, tp)
        wavelength = 9.81 * tp**2 / (2.0 * math.pi)
        print(f"| {name} | {hs:.2f} m, {tp:.1f} s | 1/{wavelength / hs:.0f} | {m['heave']:.2f} m | "
              f"{math.degrees(m['roll']):.1f} / {math.degrees(m['pitch']):.1f} deg | {m['surge']:.2f} / "
              f"{m['sway']:.2f} m | {math.degrees(m['yaw']):.1f} deg |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
