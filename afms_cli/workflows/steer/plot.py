"""Plots of `afms steer` runs (they read the run folder and never solve).

* heading.png (Fig 4-20): the swimmer's heading (direction of each period's displacement) and body angle
  (tip to head) against the period, beside the commanded wave-vector angle and, with a magnet, the
  field's angle.
* path.png (Figs 4-21, 4-23): the head's path at equal aspect, with arrows of the heading every few
  periods, the waypoints with their arrival circles and the planned polyline (navigation).
* swimmer.gif (with outputs.animation): the swimmer's centreline at the frames of frames.parquet,
  through matplotlib's Pillow writer.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from afms_cli.plotting import figure, legend_if_labelled, save, set_title
from afms_cli.engine.store import atomic_path, read_table

#: Heading arrows drawn along the path.
ARROWS = 16


def plot_run(folder: Path, summary: dict) -> list[str]:
    """Draw a steer run's plots from its tables (heading.png, path.png, and swimmer.gif with an animation).

    Parameters
    ----------
    folder : Path
        The run folder (its trajectory, periods and frames tables are read).
    summary : dict
        Its summary.json (the result says whether an animation was asked for).

    Returns
    -------
    list of str
        The file names drawn.
    """
    folder = Path(folder)
    drawn = [_heading(folder), _path(folder, summary)]
    if (folder / "frames.parquet").is_file() and summary["result"].get("animation"):
        drawn.append(_animation(folder))
    return drawn


def _heading(folder: Path) -> str:
    periods = read_table(folder / "periods.parquet")
    trajectory = read_table(folder / "trajectory.parquet")
    fig, ax = figure(7.0, 4.0)
    ax.plot(periods["period"], np.unwrap(np.radians(periods["heading_deg"])) * 180 / np.pi, "-", color="C3",
            label="swimmer heading (per period)")
    ax.plot(periods["period"], np.unwrap(np.radians(periods["body_angle_deg"])) * 180 / np.pi, ":", color="C3",
            label="swimmer body angle (tip to head)")
    if (trajectory["acoustic_force_N"] != 0).any():
        ax.plot(trajectory["period"], np.unwrap(np.radians(trajectory["acoustic_angle_deg"])) * 180 / np.pi, "--",
                color="C0", label="acoustic wave vector")
    if "field_angle_deg" in trajectory:
        ax.plot(trajectory["period"], np.unwrap(np.radians(trajectory["field_angle_deg"])) * 180 / np.pi, "-.",
                color="C2", label="magnetic field")
    ax.set_xlabel("t (periods)")
    ax.set_ylabel("angle from x (deg)")
    legend_if_labelled(ax, fontsize=8)
    set_title(ax, "Swimmer heading and the commanded actuation angles (Sec 4.8, Fig 4-20)")
    return save(fig, folder, "heading.png")


def _path(folder: Path, summary: dict) -> str:
    trajectory = read_table(folder / "trajectory.parquet")
    periods = read_table(folder / "periods.parquet")
    fig, ax = figure(6.4, 5.0)
    ax.plot(trajectory["x_um"], trajectory["y_um"], "-", color="C0", lw=0.8, label="head")
    every = max(1, len(periods) // ARROWS)
    marks = periods.iloc[::every]
    span = max(np.ptp(trajectory["x_um"]), np.ptp(trajectory["y_um"]), 1.0)
    angles = np.radians(marks["heading_deg"])
    ax.quiver(marks["x_um"], marks["y_um"], np.cos(angles), np.sin(angles), angles="xy", scale_units="xy",
              scale=12.0 / span, width=0.004, color="C3", label="heading", zorder=3)
    if (folder / "waypoints.parquet").is_file():
        waypoints = read_table(folder / "waypoints.parquet")
        start = trajectory[["x_um", "y_um"]].iloc[0].to_numpy()
        vertices = np.vstack([start, waypoints[["x_um", "y_um"]].to_numpy()])
        ax.plot(vertices[:, 0], vertices[:, 1], "k--", lw=0.8, label="planned path")
        ax.plot(waypoints["x_um"], waypoints["y_um"], "ks", ms=5, label="waypoints")
        radius = summary["result"].get("arrival_radius_um")
        if radius:
            from matplotlib.patches import Circle

            for i, (x, y) in enumerate(zip(waypoints["x_um"], waypoints["y_um"])):
                ax.add_patch(Circle((x, y), radius, fill=False, ls=":", color="k", lw=0.8,
                                    label=None if i else f"arrival radius {radius:.3g} um"))
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (um)")
    ax.set_ylabel("y (um)")
    legend_if_labelled(ax, fontsize=8)
    result = summary["result"]
    notes = [f"path length {result['path_length_um']:.4g} um" if result.get("path_length_um") is not None else None]
    if result.get("waypoints_reached") is not None and result.get("waypoints"):
        notes.append(f"waypoints reached: {result['waypoints_reached']} of {result['waypoints']}")
    set_title(ax, "Head path (Sec 4.8, Figs 4-21, 4-23)", notes)
    return save(fig, folder, "path.png")


#: Frames per second of swimmer.gif.
FPS = 12


def _animation(folder: Path) -> str:
    from PIL import Image
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    frames = read_table(folder / "frames.parquet")
    trajectory = read_table(folder / "trajectory.parquet")
    fig, ax = figure(5.0, 5.0)
    FigureCanvasAgg(fig)
    ax.plot(trajectory["x_um"], trajectory["y_um"], "-", color="0.7", lw=0.6, label="head path")
    pad = 0.1 * max(np.ptp(frames["x_um"]), np.ptp(frames["y_um"]), 1.0)
    ax.set_xlim(frames["x_um"].min() - pad, frames["x_um"].max() + pad)
    ax.set_ylim(frames["y_um"].min() - pad, frames["y_um"].max() + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (um)")
    ax.set_ylabel("y (um)")
    (line,) = ax.plot([], [], "-", color="C0", lw=2, label="centreline")
    (head,) = ax.plot([], [], "o", color="C3", ms=5, label="head")
    legend_if_labelled(ax, fontsize=7, loc="upper right")
    label = ax.set_title("")
    groups = [group for _, group in frames.groupby("frame")]

    def draw(k):
        group = groups[k]
        line.set_data(group["x_um"], group["y_um"])
        head.set_data(group["head_x_um"].iloc[:1], group["head_y_um"].iloc[:1])
        label.set_text(f"period {group['period'].iloc[0]:.1f}")

    # Blitting: the static part (axes, head path, legend) is drawn once, with the layout; each frame restores it
    # and draws only the centreline, the head and the title (matplotlib's PillowWriter would draw the whole
    # figure, its layout included, for every frame: 0.3 s a frame here).
    draw(0)
    canvas = fig.canvas
    first = io.BytesIO()
    fig.savefig(first, format="rgba", dpi=fig.dpi)  # the first frame, whole, with the layout
    images = [Image.frombuffer("RGBA", canvas.get_width_height(), first.getbuffer(), "raw", "RGBA", 0, 1)]
    fig.set_layout_engine("none")
    for artist in (line, head, label):
        artist.set_animated(True)
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    for k in range(1, len(groups)):
        draw(k)
        canvas.restore_region(background)
        for artist in (line, head, label):
            ax.draw_artist(artist)
        images.append(Image.frombuffer("RGBA", canvas.get_width_height(), bytes(canvas.buffer_rgba()), "raw", "RGBA",
                                       0, 1))
    with atomic_path(folder / "swimmer.gif") as temporary:
        images[0].save(temporary, format="GIF", save_all=True, append_images=images[1:], duration=int(1000 / FPS),
                       loop=0)
    return "swimmer.gif"
