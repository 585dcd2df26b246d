#!/usr/bin/env python3
"""Writes the paper's worlds (worlds/*.world) and the corridor map
(worlds/corridor.pgm + corridor.yaml) from the layouts below.

The obstacle layouts are not in the paper's text; they are designed here so
that the straight segment from start to goal is blocked, a detour with gaps
of at least 0.5 m exists, and no obstacle comes within 0.4 m of a start or
goal. `--check` prints those figures for every world and renders a PNG per
world to /tmp (needs ImageMagick's `convert`), as a design aid; the Rust
tests (src/model/paper_worlds.rs) check the properties on the files.

Plain Python 3, no third-party modules. Run from anywhere:
    python3 scripts/gen_worlds.py          # rewrite worlds/
    python3 scripts/gen_worlds.py --check  # figures + /tmp/pro_dueling_<world>.png
"""

import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
WORLDS = os.path.join(HERE, "..", "worlds")

ROBOT_RADIUS = 0.105  # urdf/pro_dueling_burger.urdf, Robot::footprint_radius
HEIGHT = 0.5  # obstacle and wall height (m): above the 0.182 m scan plane
WALL = 0.1  # outer wall thickness (m)
GREY = "0.5 0.5 0.5 1"

# ----------------------------------------------------------------- layouts
# cyl: (x, y, radius); box: (x, y, length_x, width_y, yaw); a "u" is three
# boxes built by u_shape(); every obstacle is (name, [parts]).


def u_shape(cx, cy, yaw, inner_w, depth, t=0.15):
    """A U whose opening faces local -x: back wall at local x = +depth/2,
    arms along local x at local y = +-(inner_w + t) / 2. Returns boxes."""
    c, s = math.cos(yaw), math.sin(yaw)

    def at(lx, ly):
        return cx + c * lx - s * ly, cy + s * lx + c * ly

    half_y = (inner_w + t) / 2.0
    back = at(depth / 2.0, 0.0) + (t, inner_w + 2 * t, yaw)
    arm_l = at(0.0, half_y) + (depth, t, yaw)
    arm_r = at(0.0, -half_y) + (depth, t, yaw)
    return [("box",) + back, ("box",) + arm_l, ("box",) + arm_r]


def cyl(x, y, r):
    return [("cyl", x, y, r)]


def bar(x, y, length, yaw, t=0.15):
    return [("box", x, y, length, t, yaw)]


LAYOUTS = {
    "discrete": {
        "size": 7.0,
        "start": (-2.5, -2.5),
        "goal": (2.0, 2.0),
        "doc": "7 x 7 m, twelve grey cylinders (radius 0.25..0.35 m); three sit on the start-goal diagonal",
        "obstacles": [
            ("cylinder_0", cyl(-1.30, -1.40, 0.30)),
            ("cylinder_1", cyl(0.20, 0.10, 0.35)),
            ("cylinder_2", cyl(1.25, 1.30, 0.30)),
            ("cylinder_3", cyl(-0.20, -2.10, 0.30)),
            ("cylinder_4", cyl(-2.30, -0.60, 0.30)),
            ("cylinder_5", cyl(1.50, -0.60, 0.30)),
            ("cylinder_6", cyl(-1.00, 1.20, 0.30)),
            ("cylinder_7", cyl(0.40, 2.30, 0.25)),
            ("cylinder_8", cyl(2.50, 0.50, 0.25)),
            ("cylinder_9", cyl(-2.40, 2.20, 0.30)),
            ("cylinder_10", cyl(1.20, -2.40, 0.30)),
            ("cylinder_11", cyl(-0.90, -0.10, 0.25)),
        ],
    },
    "u_shape": {
        "size": 5.0,
        "start": (-2.0, 0.0),
        "goal": (1.5, 1.5),
        "doc": "5 x 5 m, one U (1.9 m wide inside, 1.4 m deep) opening towards the start: "
        "the straight line runs into the U and ends at its back wall",
        "obstacles": [
            ("u_shape", u_shape(-0.20, 0.40, 0.0, 2.10, 1.40)),
        ],
    },
    "mixed1": {
        "size": 6.0,
        "start": (-2.0, 2.0),
        "goal": (2.1, -2.0),
        "doc": "6 x 6 m, a 2 m straight wall across the middle of the start-goal line, "
        "a U opening towards the wall's lower end (a trap on that detour), five cylinders",
        "obstacles": [
            ("wall", bar(0.0, 0.0, 2.0, math.pi / 4)),
            ("u_shape", u_shape(-1.55, -1.45, math.pi / 4 + math.pi, 1.0, 1.0)),
            ("cylinder_0", cyl(-1.00, 1.02, 0.25)),
            ("cylinder_1", cyl(1.20, -1.12, 0.25)),
            ("cylinder_2", cyl(1.50, 1.10, 0.30)),
            ("cylinder_3", cyl(0.10, 2.10, 0.25)),
            ("cylinder_4", cyl(2.20, 0.00, 0.25)),
        ],
    },
    "mixed2": {
        "size": 6.0,
        "start": (-2.0, -2.0),
        "goal": (2.5, 2.0),
        "doc": "6 x 6 m, a 2.2 m straight wall across the start-goal line, a U in front of the goal "
        "opening towards the start (its back wall blocks the last stretch), five cylinders",
        "obstacles": [
            ("wall", bar(-0.30, -0.50, 2.2, math.atan2(-4.5, 4.0) + math.pi)),
            ("u_shape", u_shape(1.30, 1.05, math.atan2(4.0, 4.5), 1.0, 1.1)),
            ("cylinder_0", cyl(-1.20, -1.29, 0.25)),
            ("cylinder_1", cyl(-1.90, 0.80, 0.30)),
            ("cylinder_2", cyl(1.30, -1.80, 0.30)),
            ("cylinder_3", cyl(-0.50, 2.00, 0.30)),
            ("cylinder_4", cyl(2.15, -0.30, 0.30)),
        ],
    },
    "empty": {
        "size": 10.0,
        "start": (0.0, 0.0),
        "goal": None,
        "doc": "10 x 10 m, outer walls only (for tests)",
        "obstacles": [],
    },
}

# ------------------------------------------------------------ SDF writing


def f(v):
    s = "%.6f" % v
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def geometry_xml(part):
    if part[0] == "cyl":
        return "<cylinder><radius>%s</radius><length>%s</length></cylinder>" % (f(part[3]), f(HEIGHT))
    return "<box><size>%s %s %s</size></box>" % (f(part[3]), f(part[4]), f(HEIGHT))


def part_pose(part):
    yaw = part[5] if part[0] == "box" else 0.0
    return "%s %s %s 0 0 %s" % (f(part[1]), f(part[2]), f(HEIGHT / 2), f(yaw))


def model_xml(name, parts, indent="    "):
    """One static model at the origin; each part one link (poses in the
    world frame, which is the model frame)."""
    out = [indent + '<model name="%s">' % name, indent + "  <static>true</static>"]
    for k, p in enumerate(parts):
        g = geometry_xml(p)
        out += [
            indent + '  <link name="link_%d">' % k,
            indent + "    <pose>%s</pose>" % part_pose(p),
            indent + '    <collision name="collision">',
            indent + "      <geometry>%s</geometry>" % g,
            indent + "    </collision>",
            indent + '    <visual name="visual">',
            indent + "      <geometry>%s</geometry>" % g,
            indent + "      <material><ambient>%s</ambient><diffuse>%s</diffuse></material>" % (GREY, GREY),
            indent + "    </visual>",
            indent + "  </link>",
        ]
    out.append(indent + "</model>")
    return "\n".join(out)


def outer_walls(size):
    h = size / 2.0 + WALL / 2.0
    span = size + 2 * WALL
    return [
        ("box", 0.0, h, span, WALL, 0.0),
        ("box", 0.0, -h, span, WALL, 0.0),
        ("box", h, 0.0, WALL, size, 0.0),
        ("box", -h, 0.0, WALL, size, 0.0),
    ]


def world_xml(name, lay):
    size = lay["size"]
    head = [
        '<?xml version="1.0"?>',
        "<!-- Generated by scripts/gen_worlds.py; edit the layout there. -->",
        "<!-- %s. Start %s, goal %s (config/tasks.yaml). -->" % (lay["doc"], lay["start"], lay["goal"]),
        '<sdf version="1.6">',
        '  <world name="%s">' % name,
        "    <include><uri>model://sun</uri></include>",
        "    <include><uri>model://ground_plane</uri></include>",
        model_xml("outer_walls", outer_walls(size)),
    ]
    body = [model_xml(n, parts) for n, parts in lay["obstacles"]]
    return "\n".join(head + body + ["  </world>", "</sdf>", ""])


# --------------------------------------------------------------- corridor
# A teaching-building corridor as SLAM would map it, 0.05 m cells:
# 12 m x 2.5 m free corridor along x, 0.15 m walls, three doors into small
# rooms/alcoves and one shallow niche; unknown (205) outside the building.

RES = 0.05
C_X0, C_X1, C_Y0, C_Y1 = -6.0, 6.0, -1.25, 1.25
MAP_X0, MAP_Y0, MAP_W, MAP_H = -6.5, -3.0, 260, 120
CORRIDOR_WALL = 0.15
# (side, x centre of opening, opening width, room depth, room width)
ROOMS = [
    ("north", -3.5, 1.0, 1.2, 1.8),
    ("north", 2.0, 1.0, 1.2, 1.8),
    ("south", -0.5, 1.0, 1.0, 1.6),
    ("south", 4.2, 1.5, 0.4, 1.5),  # niche: opening as wide as the room
]


def corridor_cells():
    """Free rectangles (x0, x1, y0, y1) in metres."""
    free = [(C_X0, C_X1, C_Y0, C_Y1)]
    for side, xc, door, depth, width in ROOMS:
        if side == "north":
            wy0, wy1 = C_Y1, C_Y1 + CORRIDOR_WALL
            free.append((xc - door / 2, xc + door / 2, wy0, wy1))
            free.append((xc - width / 2, xc + width / 2, wy1, wy1 + depth))
        else:
            wy0, wy1 = C_Y0 - CORRIDOR_WALL, C_Y0
            free.append((xc - door / 2, xc + door / 2, wy0, wy1))
            free.append((xc - width / 2, xc + width / 2, wy0 - depth, wy0))
    return free


def write_corridor():
    free = corridor_cells()

    def inside(rects, x, y):
        return any(x0 <= x < x1 and y0 <= y < y1 for x0, x1, y0, y1 in rects)

    grown = [(x0 - CORRIDOR_WALL, x1 + CORRIDOR_WALL, y0 - CORRIDOR_WALL, y1 + CORRIDOR_WALL) for x0, x1, y0, y1 in free]
    rows = []
    for r in range(MAP_H):
        y = MAP_Y0 + (MAP_H - 1 - r + 0.5) * RES  # image row 0 is the top
        row = []
        for c in range(MAP_W):
            x = MAP_X0 + (c + 0.5) * RES
            if inside(free, x, y):
                row.append(254)
            elif inside(grown, x, y):
                row.append(0)
            else:
                row.append(205)
        rows.append(row)
    with open(os.path.join(WORLDS, "corridor.pgm"), "wb") as fh:
        fh.write(b"P5\n# pro_dueling corridor, generated by scripts/gen_worlds.py\n%d %d\n255\n" % (MAP_W, MAP_H))
        for row in rows:
            fh.write(bytes(row))
    with open(os.path.join(WORLDS, "corridor.yaml"), "w") as fh:
        fh.write(
            "# A teaching-building corridor (the paper's real-scene test, Fig. 17) as\n"
            "# map_server reads it; generated by scripts/gen_worlds.py.\n"
            "# Corridor 12 m x 2.5 m along x (x -6..6, y -1.25..1.25), three doors, one niche.\n"
            "image: corridor.pgm\n"
            "resolution: %s\n"
            "origin: [%s, %s, 0.0]\n"
            "negate: 0\n"
            "occupied_thresh: 0.65\n"
            "free_thresh: 0.196\n" % (f(RES), f(MAP_X0), f(MAP_Y0))
        )


# ------------------------------------------------------------ design check


def seg_dist(p, a, b):
    ax, ay = a
    bx, by = b
    dx, dy = bx - ax, by - ay
    l2 = dx * dx + dy * dy
    t = 0.0 if l2 == 0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / l2))
    return math.hypot(p[0] - ax - t * dx, p[1] - ay - t * dy)


def box_corners(p):
    _, x, y, lx, ly, yaw = p
    c, s = math.cos(yaw), math.sin(yaw)
    pts = []
    for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1)):
        px, py = sx * lx / 2, sy * ly / 2
        pts.append((x + c * px - s * py, y + s * px + c * py))
    return pts


def point_dist(part, q):
    if part[0] == "cyl":
        return max(0.0, math.hypot(q[0] - part[1], q[1] - part[2]) - part[3])
    pts = box_corners(part)
    # inside test for the convex quad
    inside = all(
        (pts[(i + 1) % 4][0] - pts[i][0]) * (q[1] - pts[i][1]) - (pts[(i + 1) % 4][1] - pts[i][1]) * (q[0] - pts[i][0]) >= 0
        for i in range(4)
    )
    if inside:
        return 0.0
    return min(seg_dist(q, pts[i], pts[(i + 1) % 4]) for i in range(4))


def sample_outline(part, n=200):
    if part[0] == "cyl":
        return [(part[1] + part[3] * math.cos(2 * math.pi * k / n), part[2] + part[3] * math.sin(2 * math.pi * k / n)) for k in range(n)]
    pts = box_corners(part)
    out = []
    for i in range(4):
        a, b = pts[i], pts[(i + 1) % 4]
        for k in range(n // 4):
            t = k / (n // 4)
            out.append((a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])))
    return out


def part_gap(p, q):
    return min(min(point_dist(q, s) for s in sample_outline(p)), min(point_dist(p, s) for s in sample_outline(q)))


def check(name, lay):
    size = lay["size"]
    walls = [("outer_walls", outer_walls(size))]
    obstacles = lay["obstacles"] + walls
    parts = [p for _, ps in obstacles for p in ps]
    start, goal = lay["start"], lay["goal"]
    clear = lambda q: min((point_dist(p, q) for p in parts), default=float("inf"))
    print("== %s" % name)
    print("  start clearance %.3f m" % clear(start))
    if goal is None:
        return
    print("  goal clearance  %.3f m" % clear(goal))
    # Swept disc along the straight segment: sample it finely.
    n = 400
    seg = min(clear((start[0] + (goal[0] - start[0]) * k / n, start[1] + (goal[1] - start[1]) * k / n)) for k in range(n + 1))
    print("  straight segment clearance %.3f m (blocked if < %.3f)" % (seg, ROBOT_RADIUS))
    # Gaps between different obstacles (parts of one obstacle may touch).
    gaps = []
    for i, (ni, pi_) in enumerate(obstacles):
        for nj, pj in obstacles[i + 1 :]:
            g = min(part_gap(a, b) for a in pi_ for b in pj)
            gaps.append((g, ni, nj))
    gaps.sort()
    print("  smallest gaps: " + ", ".join("%s-%s %.2f" % (a, b, g) for g, a, b in gaps[:4]))
    # Grid search: shortest 8-connected path for the disc robot (+2 cm).
    res = 0.05
    cells = int(round(size / res))
    lo = -size / 2
    free = [[clear((lo + (i + 0.5) * res, lo + (j + 0.5) * res)) > ROBOT_RADIUS + 0.02 for j in range(cells)] for i in range(cells)]
    idx = lambda q: (int((q[0] - lo) / res), int((q[1] - lo) / res))
    import heapq

    s, g = idx(start), idx(goal)
    dist = {s: 0.0}
    heap = [(0.0, s)]
    while heap:
        d, (i, j) = heapq.heappop(heap)
        if (i, j) == g:
            break
        if d > dist[(i, j)]:
            continue
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                if di == dj == 0:
                    continue
                a, b = i + di, j + dj
                if 0 <= a < cells and 0 <= b < cells and free[a][b]:
                    nd = d + res * math.hypot(di, dj)
                    if nd < dist.get((a, b), float("inf")):
                        dist[(a, b)] = nd
                        heapq.heappush(heap, (nd, (a, b)))
    straight = math.hypot(goal[0] - start[0], goal[1] - start[1])
    if g in dist:
        print("  grid shortest path %.2f m (straight %.2f m)" % (dist[g], straight))
    else:
        print("  NO PATH")
    render(name, size, parts, start, goal)


def render(name, size, parts, start, goal):
    px = 100  # pixels per metre
    w = int(size * px) + 40
    to = lambda q: (20 + (q[0] + size / 2) * px, 20 + (size / 2 - q[1]) * px)
    cmds = []
    for p in parts:
        if p[0] == "cyl":
            cx, cy = to((p[1], p[2]))
            cmds.append("circle %.1f,%.1f %.1f,%.1f" % (cx, cy, cx + p[3] * px, cy))
        else:
            cmds.append("polygon " + " ".join("%.1f,%.1f" % to(c) for c in box_corners(p)))
    args = ["convert", "-size", "%dx%d" % (w, w), "xc:white", "-fill", "grey50"]
    for c in cmds:
        args += ["-draw", c]
    s, g = to(start), to(goal)
    args += ["-stroke", "blue", "-draw", "line %.1f,%.1f %.1f,%.1f" % (s + g)]
    args += ["-fill", "none", "-stroke", "red", "-draw", "circle %.1f,%.1f %.1f,%.1f" % (s + (s[0] + ROBOT_RADIUS * px, s[1]))]
    args += ["-draw", "circle %.1f,%.1f %.1f,%.1f" % (g + (g[0] + ROBOT_RADIUS * px, g[1]))]
    out = "/tmp/pro_dueling_%s.png" % name
    try:
        subprocess.run(args + [out], check=True)
        print("  rendered %s" % out)
    except (OSError, subprocess.CalledProcessError) as e:
        print("  (no render: %s)" % e)


def main():
    if "--check" in sys.argv:
        for name, lay in LAYOUTS.items():
            check(name, lay)
        return
    os.makedirs(WORLDS, exist_ok=True)
    for name, lay in LAYOUTS.items():
        with open(os.path.join(WORLDS, name + ".world"), "w") as fh:
            fh.write(world_xml(name, lay))
    write_corridor()


if __name__ == "__main__":
    main()
