"""A movie of one run: every frame of a trajectory drawn to scale, as MP4 or GIF.

``claysed movie TRAJ -o run.mp4`` calls :func:`render_movie`.  Each particle is a disc of
its true radius in a box of the run's width and height (µm axes), coloured by the
engine's rigid cluster (``aggregate_id``; the 10 Å gap rule for a file without one):
free particles grey, each cluster of two or more one colour, kept while it grows (the
label is the lowest member index).  A particle that straddles the periodic seam is drawn
on both sides.  Each frame carries its simulated time and a scale bar.

The figure is drawn once with matplotlib (Agg).  Each frame then only moves the discs and
recolours them, and the canvas is copied to an array.  MP4 (H.264) frames go to the
ffmpeg that the ``imageio-ffmpeg`` wheel ships; GIF frames go to Pillow.  The movie is
written to a temporary file beside the output and renamed onto it.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from claysed import quantities
from claysed.errors import ConfigError
from claysed.export import Frames, read_frames

MOVIE_SUFFIXES = (".mp4", ".gif")
FREE_COLOUR = (0.62, 0.62, 0.62)
DEFAULT_FPS = 10.0
DEFAULT_HEIGHT_PX = 720
DPI = 100


def scale_bar_length(width: float) -> float:
    """A round length [m] near a fifth of ``width``: 1, 2 or 5 times a power of ten."""
    target = width / 5.0
    power = 10.0 ** np.floor(np.log10(target))
    return float(f"{max(m * power for m in (1.0, 2.0, 5.0) if m * power <= target):.1g}")  # 5e-06, not 4.999e-06


def cluster_colours(labels, palette) -> np.ndarray:
    """RGB (N, 3) of each particle: grey when alone, else ``palette[label % len]``."""
    labels = np.asarray(labels)
    _, inverse, counts = np.unique(labels, return_inverse=True, return_counts=True)
    colours = np.asarray(palette, float)[labels % len(palette)]
    colours[counts[inverse.ravel()] < 2] = FREE_COLOUR
    return colours


def _ghosts(x, radius, width, periodic):
    """Indices and x of the copies drawn across the periodic seam (discs that straddle it)."""
    if not periodic:
        return np.empty(0, np.int64), np.empty(0)
    left = np.flatnonzero(x < radius)
    right = np.flatnonzero(x > width - radius)
    return np.concatenate([left, right]), np.concatenate([x[left] + width, x[right] - width])


def view(frames: Frames) -> tuple[float, float]:
    """Width and height [m] of the region drawn: the box, up to the highest particle top."""
    return frames.box_width, max(frames.box_height, float(np.max(frames.y + frames.radius)))


def layout(width: float, height: float, height_px: int):
    """Figure size (inches, at ``DPI``; pixels multiples of 16) and the axes rectangle
    (figure fractions) for a view ``width`` x ``height``: axes of the box's aspect plus
    margins for the labels and titles.  The axes fill the rectangle exactly."""
    fig_h = round(height_px / 16) * 16 / DPI
    axes_h = fig_h - 1.3
    fig_w = max(axes_h * width / height + 1.5, 4.0)
    fig_w = round(fig_w * DPI / 16) * 16 / DPI
    axes_w = min(fig_w - 1.4, axes_h * width / height)
    axes_h = axes_w * height / width
    return fig_w, fig_h, [1.0 / fig_w, 0.8 / fig_h, axes_w / fig_w, axes_h / fig_h]


def render_frames(frames: Frames, height_px: int = DEFAULT_HEIGHT_PX):
    """Yield each frame as an RGB uint8 array (H, W, 3); both sides multiples of 16."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import EllipseCollection
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    from claysed.figures import style

    style.apply()
    um = quantities.display_factor("x")
    width, height = view(frames)
    fig_w, fig_h, rect = layout(width, height, height_px)
    fig = plt.figure(figsize=(fig_w, fig_h), dpi=DPI)
    ax = fig.add_axes(rect)
    ax.set_xlim(0, width * um)
    ax.set_ylim(0, height * um)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel(quantities.label("x"))
    ax.set_ylabel(quantities.label("y"))
    source = "engine clusters (aggregate_id)" if frames.aggregate_source == "engine" else "10 Å gap rule"
    ax.set_title(f"colour: {source}\ngrey: free particles", loc="right", fontsize="x-small")
    bar = scale_bar_length(width)
    scale = AnchoredSizeBar(ax.transData, bar * um, f"{bar * um:g} µm", "upper right", pad=0.3, sep=3,
                            frameon=True, size_vertical=0.004 * height * um)
    scale.patch.set_alpha(0.8)
    ax.add_artist(scale)
    stamp = ax.set_title("", loc="left", fontsize="medium", family="monospace")
    palette = style.QUALITATIVE
    discs = EllipseCollection(widths=np.empty(0), heights=np.empty(0), angles=0.0, units="xy",
                              offsets=np.empty((0, 2)), offset_transform=ax.transData, linewidths=0)
    ax.add_collection(discs)
    digits = max(1, int(np.ceil(-np.log10(np.min(np.diff(frames.time)))))) if frames.num_frames > 1 else 2
    try:
        for k in range(frames.num_frames):
            x, y = frames.x[k], frames.y[k]
            ghost, ghost_x = _ghosts(x, frames.radius, width, frames.periodic)
            index = np.concatenate([np.arange(x.size), ghost])
            xy = np.column_stack([np.concatenate([x, ghost_x]), y[index]]) * um
            diameter = 2.0 * frames.radius[index] * um
            discs.set_offsets(xy)
            discs.set_widths(diameter)
            discs.set_heights(diameter)
            discs.set_facecolor(cluster_colours(frames.aggregate_id[k], palette)[index])
            stamp.set_text(f"t = {frames.time[k]:.{digits}f} s")
            fig.canvas.draw()
            yield np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()
    finally:
        plt.close(fig)


def render_movie(trajectory, output, fps: float = DEFAULT_FPS, height_px: int = DEFAULT_HEIGHT_PX) -> Path:
    """Render ``trajectory`` to ``output`` (.mp4 or .gif) at ``fps`` frames per second."""
    output = Path(output)
    suffix = output.suffix.lower()
    if suffix not in MOVIE_SUFFIXES:
        raise ConfigError(f"the movie {str(output)!r} must end in {' or '.join(MOVIE_SUFFIXES)}")
    if not (np.isfinite(fps) and 0 < fps <= 120):
        raise ConfigError(f"--fps must be in (0, 120]; got {fps}")
    if height_px < 160 or height_px > 4320:
        raise ConfigError(f"--height must be 160-4320 pixels; got {height_px}")
    frames = read_frames(trajectory)
    output.parent.mkdir(parents=True, exist_ok=True)
    tmp = output.with_name(f".{output.name}.tmp{os.getpid()}{suffix}")
    try:
        if suffix == ".mp4":
            _write_mp4(render_frames(frames, height_px), tmp, fps)
        else:
            _write_gif(render_frames(frames, height_px), tmp, fps)
        os.replace(tmp, output)
    finally:
        if tmp.exists():
            tmp.unlink()
    return output


def _write_mp4(images, path: Path, fps: float) -> None:
    import imageio_ffmpeg

    writer = None
    try:
        for image in images:
            if writer is None:
                writer = imageio_ffmpeg.write_frames(str(path), (image.shape[1], image.shape[0]), fps=fps,
                                                     codec="libx264", pix_fmt_out="yuv420p", quality=7,
                                                     macro_block_size=16, ffmpeg_log_level="error")
                writer.send(None)  # start ffmpeg
            writer.send(np.ascontiguousarray(image))
    finally:
        if writer is not None:
            writer.close()


def _write_gif(images, path: Path, fps: float) -> None:
    from PIL import Image

    pictures = [Image.fromarray(image).quantize(colors=64, method=Image.Quantize.MEDIANCUT) for image in images]
    pictures[0].save(path, format="GIF", save_all=True, append_images=pictures[1:],
                     duration=int(round(1000.0 / fps)), loop=0)
