#!/usr/bin/python3
"""Plots of a quadsim run: tools/plot.py RUN_DIR [--out DIR]

Reads RUN_DIR/log.csv and RUN_DIR/events.csv (DESIGN.md section 5) and writes PNGs with
matplotlib (Debian's python3-matplotlib; run it with /usr/bin/python3 so a pyenv python
without matplotlib does not shadow it):

  altitude.png  true, estimated and set-point altitude
  attitude.png  roll, pitch, yaw (true and estimated) and the yaw set point
  position.png  x and y against their set points, and the ground track
  motors.png    rotor speeds and throttle commands per channel

Fault activations (fault_on .. fault_off events) are shaded on every time plot, crashes
and snapshots marked with a line. Exit 2 when the folder holds no log.csv.
"""

import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display
import matplotlib.pyplot as plt  # noqa: E402


def read_log(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    cols = {name: [] for name in header}
    for r in body:
        for name, v in zip(header, r):
            try:
                cols[name].append(float(v))
            except ValueError:
                cols[name].append(math.nan)
    return cols


def read_events(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return [(float(r[0]), r[1], r[2] if len(r) > 2 else "") for r in rows[1:] if len(r) >= 2]


def fault_key(detail):
    """The fault's own description: events.csv details add " (id ..., reason)"."""
    return detail.split(" (")[0]


def fault_spans(events, t_end):
    """(t_on, t_off, label) per fault activation: each fault_off closes the oldest open
    fault_on of the same fault (faults of different lengths overlap)."""
    spans, open_ = [], []
    for t, kind, detail in events:
        if kind == "fault_on":
            open_.append((t, detail))
        elif kind == "fault_off":
            for i, (t_on, label) in enumerate(open_):
                if fault_key(label) == fault_key(detail):
                    spans.append((t_on, t, label))
                    del open_[i]
                    break
    spans += [(t_on, t_end, label) for t_on, label in open_]
    return spans


def mark(ax, spans, events):
    for i, (t0, t1, label) in enumerate(spans):
        ax.axvspan(t0, max(t1, t0 + 1e-3), color="tab:red", alpha=0.12,
                   label="fault: " + label if i == 0 else None)
    for t, kind, _ in events:
        if kind == "crash":
            ax.axvline(t, color="black", linestyle="--", linewidth=1, label="crash")
        elif kind == "motor_failure_detected":
            ax.axvline(t, color="tab:red", linestyle=":", linewidth=1, label="failure detected")
        elif kind == "snapshot":
            ax.axvline(t, color="tab:gray", linestyle=":", linewidth=1, label="snapshot")


def finish(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--out", help="folder for the PNGs (default: RUN_DIR/plots)")
    args = ap.parse_args()
    log_path = os.path.join(args.run_dir, "log.csv")
    if not os.path.exists(log_path):
        print("plot.py: %s: no log.csv (is it a quadsim run folder?)" % args.run_dir, file=sys.stderr)
        return 2
    log = read_log(log_path)
    events = read_events(os.path.join(args.run_dir, "events.csv"))
    t = log["t_s"]
    spans = fault_spans(events, t[-1] if t else 0)
    out = args.out or os.path.join(args.run_dir, "plots")
    os.makedirs(out, exist_ok=True)

    def has(name):
        return name in log and any(not math.isnan(v) for v in log[name])

    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(t, log["pos_z_m"], label="true")
    if has("est_pos_z_m"):
        ax.plot(t, log["est_pos_z_m"], label="estimate", linewidth=0.8)
    if has("sp_pos_z_m"):
        ax.plot(t, log["sp_pos_z_m"], label="set point", linestyle="--", color="gray")
    mark(ax, spans, events)
    ax.set(xlabel="t [s]", ylabel="altitude [m]", title="Altitude")
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    finish(fig, os.path.join(out, "altitude.png"))

    fig, axes = plt.subplots(3, 1, figsize=(8, 6.5), sharex=True)
    for ax, name in zip(axes, ("roll", "pitch", "yaw")):
        ax.plot(t, log[name + "_deg"], label="true")
        if has("est_%s_deg" % name):
            ax.plot(t, log["est_%s_deg" % name], label="estimate", linewidth=0.8)
        if name == "yaw" and has("sp_yaw_deg"):
            ax.plot(t, log["sp_yaw_deg"], label="set point", linestyle="--", color="gray")
        mark(ax, spans, events)
        ax.set_ylabel(name + " [deg]")
        ax.grid(alpha=0.3)
    axes[0].set_title("Attitude (roll and pitch set points follow from the position loop)")
    axes[-1].set_xlabel("t [s]")
    axes[0].legend(loc="best", fontsize=8)
    finish(fig, os.path.join(out, "attitude.png"))

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.8), gridspec_kw={"width_ratios": [2, 1]})
    for axis, colour in (("x", "tab:blue"), ("y", "tab:orange")):
        a1.plot(t, log["pos_%s_m" % axis], color=colour, label=axis)
        if has("sp_pos_%s_m" % axis):
            a1.plot(t, log["sp_pos_%s_m" % axis], color=colour, linestyle="--", linewidth=0.8,
                    label=axis + " set point")
    mark(a1, spans, events)
    a1.set(xlabel="t [s]", ylabel="position [m] (ENU)", title="Position")
    a1.legend(loc="best", fontsize=8)
    a1.grid(alpha=0.3)
    a2.plot(log["pos_x_m"], log["pos_y_m"], linewidth=0.8)
    a2.set(xlabel="x east [m]", ylabel="y north [m]", title="Ground track")
    a2.set_aspect("equal", adjustable="datalim")
    a2.grid(alpha=0.3)
    finish(fig, os.path.join(out, "position.png"))

    n = 0
    while "omega%d_radps" % n in log:
        n += 1
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    for i in range(n):
        a1.plot(t, log["omega%d_radps" % i], linewidth=0.8, label="rotor %d" % i)
        a2.plot(t, log["cmd%d" % i], linewidth=0.8, label="rotor %d" % i)
    for ax in (a1, a2):
        mark(ax, spans, events)
        ax.grid(alpha=0.3)
    a1.set(ylabel="speed [rad/s]", title="Motors")
    a2.set(xlabel="t [s]", ylabel="command (throttle)")
    a1.legend(loc="best", fontsize=8, ncol=2)
    finish(fig, os.path.join(out, "motors.png"))
    print("plots -> %s" % out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
