"""The docs' and README's overview figure (docs/img/overview.png), from the library alone:

    .venv/bin/python docs/img/overview.py

(a) Fig. 3 of the paper recomputed: the impulse of one pluck from rest against the plucking
speed v_p = R omega at w_d = 3 (exact method, gamma = 0), with the speed below which contact
is lost before the plectrum leaves the zone; (b) beyond the paper: the mean power of periodic
plucking from rest over the rotation rate omega and the overlap w_d (20 passes, the first 5
a transient), the pluck map of `snakemake design` on a coarser grid."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import plectrum  # noqa: E402
from plectrum import design  # noqa: E402
from plectrum.presentation.plotting import STYLE, save_one  # noqa: E402

OUT = Path(__file__).with_suffix(".png")


def main():
    base = plectrum.baseline()
    speeds = np.linspace(5.0, 60.0, 111)
    sweep = plectrum.exact_sweep(base, speeds, [base.w_d])
    lost = sweep[sweep["contact_end"] == "loss"]["speed"]
    omega = np.linspace(0.01, 0.3, 59)
    w_d = np.linspace(0.2, 8.0, 40)
    cells = design.pluck_map(base, omega, w_d, revolutions=20, transient=5, check=False)
    power = cells["mean_power"].to_numpy().reshape(len(omega), len(w_d))
    with plt.rc_context(STYLE):
        fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.6), layout="constrained")
        a.plot(sweep["speed"], sweep["impulse"], lw=1.2, color="C0", label="impulse $I$")
        if len(lost):
            a.axvspan(speeds[0], lost.max(), color="0.9", zorder=0,
                      label=f"contact lost in the zone ($v_p \\leq {lost.max():.1f}$)")
        a.set_xlabel("plucking speed $v_p = R\\omega$")
        a.set_ylabel("impulse $I$ of one pluck")
        a.set_title(f"(a) Fig. 3c recomputed ($w_d = {base.w_d:g}$)")
        a.legend(loc="lower right")
        mesh = b.pcolormesh(w_d, omega, power, shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=b, label="mean power (dimensionless)")
        b.set_xlabel("overlap $w_d$")
        b.set_ylabel("rotation rate $\\omega$")
        b.set_title("(b) beyond the paper: a pluck map")
        b.grid(False)
        save_one(fig, OUT)
    print(OUT)


if __name__ == "__main__":
    main()
