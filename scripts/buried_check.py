#!/usr/bin/env python3
"""How the rod's buried rule sees a drilling run's snapshots (issue 16).

The rod stops exchanging heat with the environment over every element whose
whole span lies below the soil surface, and the surface is the highest
particle top within the tool's bounding radius plus surface_margin_m of the
axis (docs/tool.md). A particle carried up the flights sits within that
reach, above the soil around the hole, and buries the elements below it. For
each snapshot of RUN_DIR this prints that surface beside the surface of the
soil around the hole (the highest top in the ring between the bounding
radius and the margin, which the flights do not reach), the elements each
one buries, and the environment's heat flow the elements between the two
would have had: h pi D L (T_ambient - T_element), with the run's h, D, L, its
ambient profile and the elements' temperatures of tool_elements.csv at the
snapshot's time (the nearest row).

    scripts/buried_check.py RUN_DIR        (a drilling run in air: convection)
"""
import csv
import math
import re
import sys
import tomllib
from pathlib import Path


def arrays(vtu_path, names):
    """The named DataArrays of an ASCII .vtu, as lists of floats."""
    text = Path(vtu_path).read_text()
    out = {}
    for name in names:
        m = re.search(r'<DataArray[^>]*Name="%s"[^>]*>(.*?)</DataArray>' % name, text, re.S)
        if not m:
            sys.exit(f"buried_check: {vtu_path} has no {name} array")
        out[name] = [float(v) for v in m.group(1).split()]
    return out


def ambient_c(profile, z):
    """The ambient temperature at height z: linear between the profile's rows, held beyond."""
    if z <= profile[0][0]:
        return profile[0][1]
    for (z0, t0), (z1, t1) in zip(profile, profile[1:]):
        if z <= z1:
            return t0 + (t1 - t0) * (z - z0) / (z1 - z0)
    return profile[-1][1]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    run = Path(sys.argv[1])
    scenario = tomllib.loads((run / "scenario.resolved.toml").read_text())
    rod = scenario["tool"]["rod"]
    if rod.get("environment") != "convection":
        sys.exit("buried_check: the run's rod does not convect (environment is not convection)")
    h = rod["convection_w_m2k"]
    d = rod["outer_diameter_m"]
    length = rod["element_length_m"]
    profile = rod.get("ambient_profile") or [[0.0, rod["ambient_temperature_c"]]]
    margin = scenario["drilling"].get("surface_margin_m", 0.005)
    axis_x, axis_y = scenario["drilling"].get("axis_m", [0.0, 0.0])

    with open(run / "tool_elements.csv") as f:
        element_rows = [[float(v) for v in row] for row in list(csv.reader(f))[1:]]

    pvd = (run / "particles.pvd").read_text()
    snapshots = re.findall(r'timestep="([^"]+)"[^>]*part="0"[^>]*file="([^"]+)"', pvd)
    tools = dict(re.findall(r'timestep="([^"]+)"[^>]*part="1"[^>]*file="([^"]+)"', pvd))
    print("time_s tip_mm surface_rule_mm surface_ring_mm buried_rule buried_ring "
          "elements_between lost_environment_w")
    for time, file in snapshots:
        if time not in tools:
            continue
        tool = arrays(run / tools[time], ["Points"])["Points"]
        tool_z = tool[2::3]
        tip = min(tool_z)
        reach = max(math.hypot(x - axis_x, y - axis_y) for x, y in zip(tool[0::3], tool[1::3]))
        p = arrays(run / file, ["Points", "radius_m"])
        xs, ys, zs, rs = p["Points"][0::3], p["Points"][1::3], p["Points"][2::3], p["radius_m"]
        rule = ring = -math.inf
        for x, y, z, r in zip(xs, ys, zs, rs):
            dist = math.hypot(x - axis_x, y - axis_y)
            if dist <= reach + margin:
                rule = max(rule, z + r)
                if dist > reach:
                    ring = max(ring, z + r)
        elements = len(element_rows[0]) - 1
        buried = lambda surface: sum(1 for e in range(elements) if tip + (e + 1) * length <= surface)
        by_rule, by_ring = buried(rule), buried(ring)
        row = min(element_rows, key=lambda r: abs(r[0] - float(time)))
        lost = 0.0
        for e in range(by_ring, by_rule):
            z = tip + (e + 0.5) * length
            lost += h * math.pi * d * length * (ambient_c(profile, z) - row[1 + e])
        print(f"{float(time):.2f} {1e3 * tip:.2f} {1e3 * rule:.2f} {1e3 * ring:.2f} "
              f"{by_rule} {by_ring} {by_rule - by_ring} {lost:.4f}")


if __name__ == "__main__":
    main()
