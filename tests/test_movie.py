"""``claysed movie``: frames drawn to scale and coloured by cluster, MP4 and GIF read back,
bad input refused naming the file, the output replaced atomically."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from claysed import movie
from claysed.export import read_frames
from claysed.figures import style

CLAYSED = [sys.executable, "-m", "claysed.cli"]
# 80 particles at 1 mol/L bond into clusters within the first second (periodic sides)
RUN = {"particles": {"num_particles": 80}, "numerics": {"duration": 1.0, "frame_interval": 0.1},
       "physics": {"ionic_strength": 1.0}}


@pytest.fixture(scope="module")
def trajectory(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("movie")
    (d / "run.yaml").write_text(yaml.safe_dump(RUN))
    done = subprocess.run([*CLAYSED, "simulate", str(d / "run.yaml"), "-o", str(d / "t.nc"), "--quiet"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return d / "t.nc"


def _axes_pixels(image, frames):
    """The pixels inside the axes (the box as drawn), from the layout the renderer uses."""
    fig_w, fig_h, (left, bottom, w, h) = movie.layout(*movie.view(frames), image.shape[0])
    rows, cols = image.shape[:2]
    assert (cols, rows) == (round(fig_w * movie.DPI), round(fig_h * movie.DPI))
    top_px, left_px = int(np.ceil(rows * (1 - bottom - h))) + 2, int(np.ceil(cols * left)) + 2
    bottom_px, right_px = int(rows * (1 - bottom)) - 2, int(cols * (left + w)) - 2
    return image[top_px:bottom_px, left_px:right_px].astype(float) / 255.0


def test_particles_are_drawn_to_scale_and_coloured_by_cluster(trajectory):
    frames = read_frames(trajectory)
    images = list(movie.render_frames(frames, height_px=720))
    assert len(images) == frames.num_frames
    assert all(im.shape[0] % 16 == 0 and im.shape[1] % 16 == 0 for im in images)
    width, height = movie.view(frames)
    covered = np.pi * np.sum(frames.radius**2) / (width * height)  # discs never overlap (Born wall)
    palette = np.asarray(style.QUALITATIVE)
    for k in (0, frames.num_frames - 1):
        pixels = _axes_pixels(images[k], frames)
        inked = np.any(pixels < 0.97, axis=-1)
        # the scale bar's box and the discs' antialiased rims: a few per cent of the axes
        assert inked.mean() == pytest.approx(covered, rel=0.2)
        grey = np.all(np.abs(pixels - movie.FREE_COLOUR) < 0.02, axis=-1)
        coloured = np.zeros(inked.shape, bool)
        for colour in palette:
            coloured |= np.all(np.abs(pixels - colour) < 0.02, axis=-1)
        labels = frames.aggregate_id[k]
        _, inverse, counts = np.unique(labels, return_inverse=True, return_counts=True)
        bonded = counts[inverse] > 1
        if k == 0:
            assert not bonded.any() and coloured.sum() == 0 and grey.sum() > 0.8 * inked.sum() - 0.01 * inked.size
        else:
            area = np.pi * frames.radius**2
            share = area[bonded].sum() / area.sum()  # share of the particles' area in clusters
            assert 0 < share < 1
            assert coloured.sum() / (coloured.sum() + grey.sum()) == pytest.approx(share, abs=0.05)


@pytest.mark.parametrize("suffix", [".mp4", ".gif"])
def test_movie_file_holds_every_frame(trajectory, tmp_path, suffix):
    out = tmp_path / f"run{suffix}"
    done = subprocess.run([*CLAYSED, "movie", str(trajectory), "-o", str(out), "--fps", "5"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    frames = read_frames(trajectory)
    first = next(movie.render_frames(frames))
    if suffix == ".mp4":
        import imageio_ffmpeg

        reader = imageio_ffmpeg.read_frames(str(out))
        meta = next(reader)
        assert meta["fps"] == 5 and tuple(meta["size"]) == (first.shape[1], first.shape[0])
        assert sum(1 for _ in reader) == frames.num_frames
    else:
        from PIL import Image

        with Image.open(out) as gif:
            assert gif.n_frames == frames.num_frames and gif.size == (first.shape[1], first.shape[0])
            assert gif.info["duration"] == 200
    assert [p.name for p in tmp_path.iterdir()] == [out.name]


def test_scale_bar_is_a_round_length():
    assert movie.scale_bar_length(31e-6) == 5e-6
    assert movie.scale_bar_length(11e-6) == 2e-6
    assert movie.scale_bar_length(4e-4) == 5e-5


@pytest.mark.parametrize("damage", ["truncated", "foreign"])
def test_bad_input_is_one_line_naming_the_file(trajectory, tmp_path, damage):
    bad = tmp_path / "bad.nc"
    bad.write_bytes(trajectory.read_bytes()[:3000] if damage == "truncated" else b"GIF89a not a trajectory")
    out = tmp_path / "run.mp4"
    out.write_bytes(b"an earlier movie")
    done = subprocess.run([*CLAYSED, "movie", str(bad), "-o", str(out)], capture_output=True, text=True)
    assert done.returncode == 2
    assert len(done.stderr.strip().splitlines()) == 1 and str(bad) in done.stderr
    assert out.read_bytes() == b"an earlier movie" and sorted(p.name for p in tmp_path.iterdir()) == ["bad.nc",
                                                                                                       "run.mp4"]


def test_unknown_suffix_is_refused(trajectory, tmp_path):
    done = subprocess.run([*CLAYSED, "movie", str(trajectory), "-o", str(tmp_path / "run.avi")],
                          capture_output=True, text=True)
    assert done.returncode == 2 and ".mp4 or .gif" in done.stderr
