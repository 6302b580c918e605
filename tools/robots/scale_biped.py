#!/usr/bin/env python3
"""Writes a uniformly scaled copy of a biped: its URDF and its description.

Every length is multiplied by k, every mass by k^3 and every inertia by k^5 (a copy made of the
same material); the actuators are scaled as dynamic similarity asks (docs/walker.md#robots-of-other-sizes):
effort limits and joint friction by k^4, velocity limits by k^-1/2, joint damping by k^4.5. Joint
angles and their limits do not change; the description's standing base position is scaled.

    python3 tools/robots/scale_biped.py examples/achilles/achilles.yaml 1.3 --out /tmp/big
    # writes /tmp/big/achilles_x1.3.urdf and /tmp/big/achilles_x1.3.yaml
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

import yaml


def numbers(text):
    return [float(x) for x in text.split()]


def text_of(values):
    return " ".join(repr(v) for v in values)


def scale_urdf(root, k):
    def scale_attr(element, name, factor):
        if element is not None and name in element.attrib:
            element.set(name, text_of([v * factor for v in numbers(element.get(name))]))

    for origin in root.iter("origin"):
        scale_attr(origin, "xyz", k)
    for mass in root.iter("mass"):
        scale_attr(mass, "value", k ** 3)
    for inertia in root.iter("inertia"):
        for name in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
            scale_attr(inertia, name, k ** 5)
    for sphere in root.iter("sphere"):
        scale_attr(sphere, "radius", k)
    for cylinder in root.iter("cylinder"):
        scale_attr(cylinder, "radius", k)
        scale_attr(cylinder, "length", k)
    for box in root.iter("box"):
        scale_attr(box, "size", k)
    for mesh in root.iter("mesh"):
        mesh.set("scale", text_of([v * k for v in numbers(mesh.get("scale", "1 1 1"))]))
    for joint in root.iter("joint"):
        prismatic = joint.get("type") == "prismatic"
        limit = joint.find("limit")
        if limit is not None:
            # a prismatic joint's effort is a force (k^3), its speed a length rate (k^1/2)
            scale_attr(limit, "effort", k ** (3 if prismatic else 4))
            scale_attr(limit, "velocity", k ** (0.5 if prismatic else -0.5))
            if prismatic:
                scale_attr(limit, "lower", k)
                scale_attr(limit, "upper", k)
        dynamics = joint.find("dynamics")
        if dynamics is not None:
            scale_attr(dynamics, "damping", k ** (2.5 if prismatic else 4.5))
            scale_attr(dynamics, "friction", k ** (3 if prismatic else 4))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("description", help="the biped's description YAML (its urdf key names the model)")
    parser.add_argument("scale", type=float, help="length factor k > 0")
    parser.add_argument("--out", required=True, help="output folder (created)")
    parser.add_argument("--name", help="name of the copy (default: NAME_xK)")
    args = parser.parse_args()
    if not (args.scale > 0 and args.scale < 100):
        sys.exit(f"scale_biped: the scale must be in (0, 100), got {args.scale}")
    with open(args.description) as f:
        description = yaml.safe_load(f)
    urdf = os.path.join(os.path.dirname(os.path.abspath(args.description)), description["urdf"])
    tree = ET.parse(urdf)
    scale_urdf(tree.getroot(), args.scale)
    name = args.name or f"{description.get('name', 'biped')}_x{args.scale:g}"
    tree.getroot().set("name", name)
    os.makedirs(args.out, exist_ok=True)
    tree.write(os.path.join(args.out, name + ".urdf"), xml_declaration=True, encoding="utf-8")
    description["name"] = name
    description["urdf"] = name + ".urdf"
    standing = description["standing"]
    standing["base_position"] = [v * args.scale for v in standing["base_position"]]
    with open(os.path.join(args.out, name + ".yaml"), "w") as f:
        f.write(f"# {args.description} scaled by {args.scale:g} (tools/robots/scale_biped.py)\n")
        yaml.safe_dump(description, f, sort_keys=False)
    print(os.path.join(args.out, name + ".yaml"))


if __name__ == "__main__":
    main()
