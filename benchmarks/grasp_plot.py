"""Figure of the grasp demo (catalog B.9): the 4 m x 2 m block in the x-z plane, the 36
candidate contacts with their inward normals, and the contacts a solve touches, labelled with
their normal forces (N).

Input: problems/grasp.py on data/grasp.dat, solved by bonmin (options: pyamplify.demos.
BONMIN_NONCONVEX, or Bonmin's defaults with --defaults). Contact positions are the model's
own outputs y (frame origins), normals its Jacobian rows J (translation columns x, z).
Output: benchmarks/results/grasp.png (or --output PATH).
Run: python benchmarks/grasp_plot.py
"""
from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from pyomo.environ import value  # noqa: E402

import pyamplify  # noqa: E402
from pyamplify.demos import BONMIN_NONCONVEX  # noqa: E402
from pyamplify.tja import jac_view, row_value  # noqa: E402

OUT = Path(__file__).resolve().parent / "results" / "grasp.png"
PHASE, NODE = 1, 0
X, Z = 1, 3          # world x and z: translation joints q1, q3 and rows 1, 3 of a group


def contacts(m) -> list[dict]:
    """Per candidate: position (x, z), inward normal (x, z), touched?, normal force (N)."""
    out = []
    for k in m.CONTACTS:
        row = jac_view(m, PHASE, k + int(m.pos["n"]) - 1, NODE)
        out.append({
            "pos": tuple(value(row_value(m, "y", PHASE, k + a - 1, NODE)) for a in (X, Z)),
            "normal": tuple(value(row[j]) if j in row else 0.0 for j in (X, Z)),
            "on": value(m.c[k]) > 0.5,
            "force": value(m.f[PHASE, k + int(m.pos["n"]) - 1, NODE])})
    return out


def draw(result, path: Path, options_label: str) -> None:
    """Block outline, candidates (grey normals) and touched contacts (red, force labels)."""
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.add_patch(plt.Rectangle((-2, -1), 4, 2, fill=False, lw=2))
    for n, c in enumerate(contacts(result.instance)):
        (x, z), (nx, nz) = c["pos"], c["normal"]
        gap = 0.45 + 0.2 * (n % 2)      # stagger neighbouring labels
        ax.arrow(x - 0.35 * nx, z - 0.35 * nz, 0.3 * nx, 0.3 * nz, head_width=0.06,
                 color="tab:red" if c["on"] else "0.6", length_includes_head=True)
        ax.plot(x, z, "o", color="tab:red" if c["on"] else "0.4", ms=6 if c["on"] else 3)
        if c["on"]:
            ax.annotate(f"{c['force']:.3g}", (x - gap * nx, z - gap * nz), fontsize=6,
                        ha="center", va="center", color="tab:red")
    fingers = sum(c["on"] for c in contacts(result.instance))
    ax.set_title(f"grasp: {fingers} fingers, bonmin {result.status} ({options_label}); "
                 f"published optimum 4; labels: normal force (N)", fontsize=9)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_aspect("equal")
    ax.set_xlim(-2.8, 2.8)
    ax.set_ylim(-1.8, 1.8)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--defaults", action="store_true", help="Bonmin's default options")
    p.add_argument("--output", type=Path, default=OUT)
    args = p.parse_args(argv)
    options = {} if args.defaults else BONMIN_NONCONVEX
    label = ", ".join(f"{k}={v}" for k, v in options.items()) or "default options"
    result = pyamplify.solve("grasp", solver="bonmin", options=options)
    draw(result, args.output, label)
    print(f"{args.output}: {result.status}, objective {result.objective}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
