"""Pictures of a flight: trajectory (top view and 3-D) and altitude, heading, swing in time."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hexafz.flight.mission import Mission
from hexafz.flight.telemetry import TelemetryWriter


def flight_plots(out: Path, telemetry: TelemetryWriter, mission: Mission) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    col = telemetry.column
    t = np.asarray(col("time"))
    x, y, z = (np.asarray(col(c)) for c in ("x", "y", "z"))
    targets = np.array([w.position for w in mission.waypoints])
    start = mission.scene.start_position

    fig = plt.figure(figsize=(12, 5.5))
    ax = fig.add_subplot(1, 2, 1)
    for o in mission.scene.world.obstacles:
        (x0, y0, _), (x1, y1, _) = o.aabb()
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color="0.85", zorder=0))
    ax.plot(x, y, lw=1.2, label="vehicle")
    px, py = np.asarray(col("payload_x")), np.asarray(col("payload_y"))
    if not np.isnan(px).all():
        ax.plot(px, py, lw=0.6, alpha=0.6, label="payload")
    ax.plot(*start[:2], "ks", label="start")
    ax.plot(targets[:, 0], targets[:, 1], "r^", label="waypoints")
    for i, w in enumerate(mission.waypoints, start=1):
        ax.annotate(str(i), w.position[:2], textcoords="offset points", xytext=(4, 4))
        if w.heading is not None:
            ax.plot(*w.heading, "gx")
    ax.set_xlabel("x east (m)")
    ax.set_ylabel("y north (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"{mission.name}: top view")
    ax.legend(loc="best", fontsize=8)
    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    ax3.plot(x, y, z, lw=1.2)
    ax3.scatter(targets[:, 0], targets[:, 1], targets[:, 2], c="r", marker="^")
    ax3.set_xlabel("x (m)")
    ax3.set_ylabel("y (m)")
    ax3.set_zlabel("z (m)")
    ax3.set_title("trajectory")
    fig.tight_layout()
    fig.savefig(out / "trajectory.png", dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(3, 1, figsize=(11, 8), sharex=True)
    wp = np.asarray(col("waypoint"))
    changes = t[1:][np.diff(wp) != 0] if len(wp) > 1 else np.array([])
    axes[0].plot(t, z, label="altitude z")
    axes[0].plot(t, np.asarray(col("gpsZ_setpoint")), "--", label="setpoint")
    axes[0].set_ylabel("z (m)")
    # unwrapped, so a turn through +-180 degrees reads as the turn it is
    yaw = np.unwrap(np.asarray(col("yaw")))
    yaw_sp = np.asarray(col("yaw_setpoint"))
    yaw_sp = yaw + (yaw_sp - yaw + np.pi) % (2 * np.pi) - np.pi
    axes[1].plot(t, np.degrees(yaw), label="yaw")
    axes[1].plot(t, np.degrees(yaw_sp), "--", label="setpoint")
    axes[1].set_ylabel("heading (deg, unwrapped)")
    swing = np.asarray(col("swing_deg"))
    swing = np.where(np.asarray(col("cable_slack")) == 1.0, np.nan, swing)  # on the ground
    axes[2].plot(t, swing, label="swing (taut cable)")
    axes[2].axhline(5.0, color="0.6", lw=0.8, ls=":")
    axes[2].set_ylabel("swing (deg)")
    axes[2].set_xlabel("time (s)")
    for a in axes:
        for c in changes:
            a.axvline(c, color="r", lw=0.6, alpha=0.5)
        a.legend(loc="upper right", fontsize=8)
        a.grid(alpha=0.3)
    axes[0].set_title(f"{mission.name}: red lines mark waypoint arrivals")
    fig.tight_layout()
    fig.savefig(out / "timeseries.png", dpi=110)
    plt.close(fig)
    return ["trajectory.png", "timeseries.png"]

