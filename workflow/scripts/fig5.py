"""Fig. 5: response of the model to the paper's verification inputs (Sec. 7, Eq. 22).

The paper's Fig. 5 compares its MATLAB model with an ADAMS multibody model. We have no
ADAMS model, so this figure shows our model only, integrated with SciPy's solve_ivp
(DOP853, rtol 1e-10, atol 1e-12) from x0 = (0.5, 0, 0, 0, 0, 0) over t in [0, 2] s, once
per cable-sign convention (``paper``: W = J_x^T as printed; ``physical``: W = [-J_c^T | e_z]),
with the default kinematics option. Panels: (a) z, (b) roll beta, (c) pitch alpha.

Run by Snakemake (output paths from ``snakemake.output``) or standalone:

    python workflow/scripts/fig5.py paper_figures/fig5.pdf paper_figures/fig5.png [--params FILE]

Prints the final values z(2), alpha(2), beta(2) for both signs.
"""

import argparse
import os
import sys
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")
import matplotlib  # noqa: E402

matplotlib.use("Agg")

try:  # the project is normally installed in the venv; otherwise use this checkout
    import methods  # noqa: F401
except ImportError:  # standalone: <repo>/workflow/scripts/fig5.py; Snakemake: run from <repo>
    for _root in (Path(__file__).resolve().parents[2], Path.cwd()):
        if (_root / "methods" / "cdpr.py").is_file():
            sys.path.insert(0, str(_root))
            break

import numpy as np  # noqa: E402

from methods.config import load_params  # noqa: E402
from methods.plotting import SIGN_STYLE, new_figure, save_figure, style  # noqa: E402
from methods.verification import DEFAULT_ATOL, DEFAULT_METHOD, DEFAULT_RTOL, simulate_eq22  # noqa: E402

SIGNS = ("paper", "physical")


def compute(params_file=None, n=401):
    """{sign: (t, x)} for the Eq. 22 run under each cable sign."""
    out = {}
    for sign in SIGNS:
        p = load_params(params_file, overrides={"model": {"cable_sign": sign}})
        out[sign] = (p, *simulate_eq22(p, t_end=2.0, n=n))
    return out


def draw(runs):
    with style():
        fig = new_figure(figsize=(7.0, 5.2))
        axes = fig.subplots(3, 1, sharex=True)
        panels = [
            (0, 1.0, "(a) platform centre height", "$z$ (m)"),
            (4, 180 / np.pi, "(b) roll angle", r"$\beta$ (deg)"),
            (2, 180 / np.pi, "(c) pitch angle", r"$\alpha$ (deg)"),
        ]
        for ax, (row, scale, title, ylabel) in zip(axes, panels):
            for sign, (p, t, x) in runs.items():
                st = SIGN_STYLE[sign]
                ax.plot(t, scale * x[row], color=st["color"], linestyle=st["linestyle"], label=st["label"])
            ax.set_title(title, loc="left")
            ax.set_ylabel(ylabel)
        axes[-1].set_xlabel("time $t$ (s)")
        axes[-1].set_xlim(0.0, 2.0)
        axes[0].legend(loc="upper left", frameon=False)
        kin = next(iter(runs.values()))[0].kinematics
        fig.suptitle(
            "Fig. 5 reproduction: response to the Eq. 22 inputs, solve_ivp "
            f"{DEFAULT_METHOD} (rtol {DEFAULT_RTOL:g}, atol {DEFAULT_ATOL:g})\n"
            f"no ADAMS model here (the paper compares MATLAB vs ADAMS); kinematics: {kin}",
            fontsize=9,
        )
    return fig


def final_values(runs):
    rows = []
    for sign, (p, t, x) in runs.items():
        rows.append((sign, t[-1], x[0, -1], x[2, -1], x[4, -1]))
    return rows


def main(outputs, params_file=None):
    runs = compute(params_file)
    fig = draw(runs)
    save_figure(fig, outputs)
    for sign, t, z, alpha, beta in final_values(runs):
        print(
            f"{sign:8s} t = {t:.1f} s: z = {z:.6f} m, alpha = {alpha:+.6f} rad ({np.degrees(alpha):+.4f} deg), "
            f"beta = {beta:+.6f} rad ({np.degrees(beta):+.4f} deg)"
        )
    return runs


if "snakemake" in globals():
    _sm = globals()["snakemake"]
    main([str(o) for o in _sm.output], _sm.params.get("params_file") if hasattr(_sm.params, "get") else None)
elif __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("outputs", nargs="+", help="figure files to write (.pdf, .png, .svg)")
    ap.add_argument("--params", default=None, help="YAML parameter override file (partial trees allowed)")
    args = ap.parse_args()
    main(args.outputs, args.params)
