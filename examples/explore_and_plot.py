#!/usr/bin/env python3
"""Explores a world with semex and draws the hybrid map over the building.

    PYTHONPATH=build/python python3 examples/explore_and_plot.py --world two-rooms --out map.png

The picture: the world's walls (dark), furniture (tan) and unknown space (grey); the true
path (light blue); the image nodes coloured by construct; odometry edges (grey) and loop
edges (red); the transition regions as segments across their openings (green: verified,
orange: rejected, grey: other) named TR<id>. The map frame is the odometry frame, which
starts at the robot's true start pose, so the map lies over the world as estimated.
"""

import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import semex  # noqa: E402

TR_COLOURS = {"verified": "tab:green", "rejected": "tab:orange"}
# Construct colours: none of the TRs' (green, orange) or the loop edges' (red).
CONSTRUCT_COLOURS = ["tab:blue", "tab:purple", "tab:cyan", "tab:brown", "tab:pink", "tab:olive", "gold", "navy"]


def world_picture(world):
    """The world as an RGB image: free white, walls dark, unknown grey, furniture tan."""
    colours = np.array([[255, 255, 255], [60, 60, 60], [200, 200, 200]], dtype=np.uint8)
    picture = colours[np.minimum(world.occupancy, 2)]
    picture[world.furniture_ids > 0] = [222, 200, 160]
    return picture


def draw_world(ax, world):
    x0, y0 = world.origin
    w, h = world.size_m
    ax.imshow(world_picture(world), origin="lower", extent=[x0, x0 + w, y0, y0 + h], interpolation="nearest")


def draw_map(ax, m):
    index = {node_id: i for i, node_id in enumerate(m.node_ids)}
    poses = m.poses
    for (a, b), kind in zip(m.edge_array, m.edge_kinds):
        p, q = poses[index[a]], poses[index[b]]
        loop = kind == "loop"
        ax.plot([p[0], q[0]], [p[1], q[1]], color="tab:red" if loop else "0.45", lw=2.0 if loop else 1.0,
                zorder=3 if loop else 2)
    construct_of = np.array([node.construct for node in m.nodes])
    for k, c in enumerate(m.constructs):
        at = poses[construct_of == c.id]
        ax.scatter(at[:, 0], at[:, 1], s=28, color=CONSTRUCT_COLOURS[k % len(CONSTRUCT_COLOURS)], edgecolors="black", linewidths=0.5, zorder=4,
                   label=f"{c.name} ({c.label}, {len(c.nodes)} nodes)")
        # Each node's heading as a short tick.
        ax.quiver(at[:, 0], at[:, 1], np.cos(at[:, 2]), np.sin(at[:, 2]), color=CONSTRUCT_COLOURS[k % len(CONSTRUCT_COLOURS)], scale=40, width=0.003,
                  zorder=4)
    # Legend entries for the edges and the TRs drawn.
    ax.plot([], [], color="0.45", lw=1.0, label="odometry edge")
    if "loop" in m.edge_kinds:
        ax.plot([], [], color="tab:red", lw=2.0, label="loop edge")
    for status in sorted({t.status for t in m.trs}):
        ax.plot([], [], color=TR_COLOURS.get(status, "0.5"), lw=4, label=f"TR ({status})")
    for t in m.trs:
        a, b = t.endpoints
        colour = TR_COLOURS.get(t.status, "0.5")
        ax.plot([a[0], b[0]], [a[1], b[1]], color=colour, lw=4, solid_capstyle="round", zorder=5)
        ax.annotate(f"TR{t.id}", t.midpoint, xytext=(4, 4), textcoords="offset points", fontsize=8, color=colour,
                    weight="bold", zorder=6)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="two-rooms", help="built-in name or world file (default: two-rooms)")
    parser.add_argument("--seed", type=int, default=1, help="noise seed")
    parser.add_argument("--config", help="YAML config, as semex explore --config")
    parser.add_argument("--model", help="place model file (default: the default model, trained on first use)")
    parser.add_argument("--map-out", help="also save the map folder here")
    parser.add_argument("--out", required=True, help="PNG to write")
    args = parser.parse_args(argv)

    try:
        world = semex.load_world(args.world)
        model = semex.load_model(args.model) if args.model else None
        result = semex.explore(world, seed=args.seed, config=args.config, model=model)
    except semex.Error as e:
        print(f"explore_and_plot: error: {e}", file=sys.stderr)
        return 2
    if args.map_out:
        result.map.save(args.map_out)
    s = result.summary

    fig, ax = plt.subplots(figsize=(10, 10 * world.size_m[1] / world.size_m[0] + 1.2))
    draw_world(ax, world)
    ax.plot(result.trajectory[:, 1], result.trajectory[:, 2], color="tab:blue", alpha=0.35, lw=1.0, zorder=1,
            label="true path")
    draw_map(ax, result.map)
    ax.set_title(f"{world.name}: {s['nodes']} nodes, {len(result.map.constructs)} constructs, TRs {s['trs_found']}/{s['trs_true']}, "
                 f"coverage {100 * s['coverage']:.0f} %, {s['terminated']}", fontsize=10)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=3, fontsize=8, frameon=False)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"explored {world.name}: {s['nodes']} nodes, TRs {s['trs_found']}/{s['trs_true']}, coverage "
          f"{100 * s['coverage']:.1f} %, {s['terminated']}; wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
