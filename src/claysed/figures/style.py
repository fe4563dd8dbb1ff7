"""The shared look of claysed figures."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")  # figures are written to files; never needs a display

import matplotlib.pyplot as plt  # noqa: E402
import seaborn as sns  # noqa: E402


def apply() -> None:
    """Set the seaborn theme used by every claysed figure."""
    sns.set_theme(context="paper", style="ticks", font_scale=1.1)


def wrap(text: str, width_inches: float, fontsize: float = 9.0) -> str:
    """``text`` broken into lines that fit ``width_inches`` at ``fontsize`` [pt].

    A character of the default sans-serif font is about 0.55 em wide; the estimate errs
    towards shorter lines."""
    import textwrap

    chars = max(12, int(width_inches * 72.0 / (0.58 * fontsize)))
    return "\n".join(textwrap.wrap(text, chars, break_on_hyphens=False))


def label_lines(text: str) -> str:
    """An axis label on two lines, broken before its first parenthesis (a long y label
    that would otherwise run past the axes)."""
    head, sep, tail = text.partition(" (")
    return f"{head}\n({tail}" if sep else text


def values_text(symbol: str, values, unit: str) -> str:
    """"I = 0.001, 0.01 mol/L" style list of condition values (already in ``unit``)."""
    return f"{symbol} = {', '.join(f'{v:g}' for v in values)} {unit}"


def footnote(fig: plt.Figure, text: str) -> None:
    """A note under everything else of a constrained-layout figure, right-aligned.

    Drawn as the figure's supxlabel, the one bottom text that constrained layout makes room
    for, so it never touches an axis label whatever the number of panels."""
    fig.supxlabel(text, x=0.99, ha="right", fontsize="x-small")


# a qualitative palette of well-separated colours without grey (grey marks free particles)
QUALITATIVE = [c for i, c in enumerate(sns.color_palette("tab10")) if i != 7]


def save(fig: plt.Figure, path, dpi: int = 150) -> None:
    """Write ``fig`` to ``path`` atomically (temporary file, then rename) and close it."""
    import os
    from pathlib import Path

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}{path.suffix}")
    fig.savefig(tmp, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)
