"""The picture of a run (README, docs/guide/output.md), drawn from its MCAP file alone.

Usage: python3 docs/picture.py FILE.mcap OUT.png [TIME]
Needs the PyPI packages mcap, mcap-protobuf-support and matplotlib (tests/run installs the
first two; matplotlib comes with vtk). Draws, at the frame nearest TIME (default: the last):
the grains seen from the side (x-z), at their true size, the moving ones coloured by speed on
the file's own viridis scale, the fixed bed in sand; the wall-parallel slice of u as the file
records it; and the cross-section of u.
"""
import struct
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import PatchCollection
from matplotlib.patches import Circle
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory


def frames(path):
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        meta = {c.topic: dict(c.metadata) for c in reader.get_summary().channels.values()}
        out = {}
        for schema, channel, message, msg in reader.iter_decoded_messages(
            topics=["/particles/state", "/fluid/u_wall_parallel", "/fluid/u_cross_section"]
        ):
            out.setdefault(channel.topic, []).append((message.log_time * 1e-9, msg))
    return out, meta


def nearest(series, t):
    return min(series, key=lambda s: abs(s[0] - t)) if t is not None else series[-1]


def grid_image(msg):
    n = len(msg.data) // msg.cell_stride
    values = struct.unpack_from("<%df" % n, msg.data, 0)
    cols = msg.column_count
    rows = n // cols
    return [list(values[r * cols:(r + 1) * cols]) for r in range(rows)], cols * msg.cell_size.x, rows * msg.cell_size.y


def main():
    path, out = sys.argv[1], sys.argv[2]
    when = float(sys.argv[3]) if len(sys.argv) > 3 else None
    data, meta = frames(path)
    t, state = nearest(data["/particles/state"], when)
    top = float(meta.get("/fluid/u_wall_parallel/image", {}).get("max", "nan"))
    fig = plt.figure(figsize=(10, 6.2), dpi=110)
    side = fig.add_axes([0.07, 0.55, 0.86, 0.38])
    moving = [p for p in state.particles if not p.fixed]
    fixed = [p for p in state.particles if p.fixed]
    side.add_collection(PatchCollection([Circle((p.position[0] * 1e3, p.position[2] * 1e3), p.diameter * 5e2) for p in fixed], facecolor="#dbb873", edgecolor="#8a6d3b", linewidth=0.3))
    speeds = [sum(v * v for v in p.velocity) ** 0.5 for p in moving]
    grains = PatchCollection([Circle((p.position[0] * 1e3, p.position[2] * 1e3), p.diameter * 5e2) for p in moving], cmap="viridis", edgecolor="k", linewidth=0.3)
    grains.set_array(speeds)
    grains.set_clim(0.0, top if top == top else max(speeds + [1e-9]))
    side.add_collection(grains)
    xs = [p.position[0] * 1e3 for p in state.particles]
    side.set_xlim(min(xs) - 0.5, max(xs) + 0.5)
    side.set_ylim(0.0, max(p.position[2] for p in state.particles) * 1e3 + 1.0)
    side.set_aspect("equal")
    side.set_xlabel("x [mm]")
    side.set_ylabel("z [mm]")
    side.set_title("%s at t = %.3f s: grains from the side, coloured by speed" % (path.rsplit("/", 1)[-1], t))
    fig.colorbar(grains, ax=side, label="grain speed [m/s]", fraction=0.03, pad=0.01)
    for k, (topic, title, xl, yl) in enumerate([
        ("/fluid/u_wall_parallel", "u on the wall-parallel slice", "x [mm]", "y [mm]"),
        ("/fluid/u_cross_section", "u on the cross-section x = 0", "y [mm]", "z [mm]"),
    ]):
        if topic not in data:
            continue
        _, msg = nearest(data[topic], t)
        img, w, h = grid_image(msg)
        ax = fig.add_axes([0.07 + 0.47 * k, 0.08, 0.38, 0.36])
        im = ax.imshow(img, origin="lower", extent=[0, w * 1e3, 0, h * 1e3], cmap="viridis", vmin=0.0, vmax=top, aspect="equal")
        ax.set_title(title)
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        fig.colorbar(im, ax=ax, label="u [m/s]", fraction=0.046, pad=0.02)
    fig.savefig(out)


if __name__ == "__main__":
    main()
