#!/usr/bin/env python3
"""Drops the <visual> elements of a URDF whose mesh file is not kept in the test data.

usage: strip_meshes.py IN.urdf OUT.urdf KEPT_MESH_BASENAME...
Only whole <visual>...</visual> elements that reference a mesh not listed are removed; the
kinematics, inertias, collisions and limits stay byte for byte as published.
"""
import re
import sys

src, dst, kept = sys.argv[1], sys.argv[2], set(sys.argv[3:])
text = open(src, encoding="utf-8").read()


def keep(match):
    block = match.group(0)
    mesh = re.search(r'<mesh\s+filename="([^"]+)"', block)
    if mesh and mesh.group(1).rsplit("/", 1)[-1] not in kept:
        return ""
    return block


out, n = re.subn(r"[ \t]*<visual>.*?</visual>\s*?\n", keep, text, flags=re.S)
open(dst, "w", encoding="utf-8").write(out)
