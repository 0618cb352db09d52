#!/usr/bin/env python3
"""Writes the fuzzers' seed corpus (corpus/<target>/): small valid files of every variant
each reader accepts, and tiny closed solids with labels for the decompose target.
Run from anywhere; it rewrites corpus/ next to this script."""
import os, shutil, struct

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.join(here, "corpus")

def box(lo=(0, 0, 0), hi=(1, 1, 1)):
    pts = [((hi[0] if i & 1 else lo[0]), (hi[1] if i & 2 else lo[1]), (hi[2] if i & 4 else lo[2])) for i in range(8)]
    faces = [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4),
             (2, 6, 3), (3, 6, 7), (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]
    return pts, faces

TET = ([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)], [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)])

def lprism():
    """An L-shaped prism whose two arms meet along the plane x = 1: one concave crease
    (at (1, 1)) and flat edges; faces labelled by arm."""
    outline = [(0, 0), (1, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]  # CCW seen from +z
    n = len(outline)
    pts = [(x, y, 0.0) for x, y in outline] + [(x, y, 1.0) for x, y in outline]
    faces, labels = [], []
    caps = [((1, 2, 3), 0), ((1, 3, 4), 0), ((0, 1, 4), 1), ((0, 4, 5), 1), ((0, 5, 6), 1)]
    for (a, b, c), lab in caps:
        faces += [(a, c, b), (a + n, b + n, c + n)]; labels += [lab, lab]
    side_label = [1, 0, 0, 0, 1, 1, 1]
    for i in range(n):
        j = (i + 1) % n
        faces += [(i, j, j + n), (i, j + n, i + n)]; labels += [side_label[i]] * 2
    return pts, faces, labels

def off(pts, faces, header="OFF", extra=""):
    s = f"{header}\n# seed\n{len(pts)} {len(faces)} 0\n"
    s += "".join(f"{x:g} {y:g} {z:g}{extra}\n" for x, y, z in pts)
    s += "".join(f"{len(f)} " + " ".join(map(str, f)) + "\n" for f in faces)
    return s.encode()

def obj(pts, faces, style=0):
    s = "# seed\nmtllib a.mtl\no thing\n" + "".join(f"v {x:g} {y:g} {z:g}\n" for x, y, z in pts)
    s += "vt 0 0\nvn 0 0 1\ns off\n"
    for f in faces:
        if style == 0: s += "f " + " ".join(str(i + 1) for i in f) + "\n"
        elif style == 1: s += "f " + " ".join(f"{i + 1}/1/1" for i in f) + "\n"
        elif style == 2: s += "f " + " ".join(f"{i + 1}//1" for i in f) + "\n"
        else: s += "f " + " ".join(str(i - len(pts)) for i in f) + "\n"
    return s.encode()

def ply_ascii(pts, faces):
    s = f"ply\nformat ascii 1.0\ncomment seed\nelement vertex {len(pts)}\nproperty float x\nproperty float y\nproperty float z\n"
    s += f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
    s += "".join(f"{x:g} {y:g} {z:g}\n" for x, y, z in pts)
    s += "".join(f"{len(f)} " + " ".join(map(str, f)) + "\n" for f in faces)
    return s.encode()

def ply_binary(pts, faces, big=False, double=False):
    e = ">" if big else "<"
    t, c = ("double", "d") if double else ("float", "f")
    h = f"ply\nformat binary_{'big' if big else 'little'}_endian 1.0\nelement vertex {len(pts)}\n"
    h += f"property {t} x\nproperty {t} y\nproperty {t} z\nproperty uchar red\n"
    h += f"element face {len(faces)}\nproperty list uchar uint vertex_indices\nproperty int flags\n"
    h += "element other 1\nproperty short s\nend_header\n"
    b = h.encode()
    for p in pts: b += struct.pack(e + c * 3 + "B", *p, 7)
    for f in faces: b += struct.pack(e + "B" + "I" * len(f) + "i", len(f), *f, 0)
    b += struct.pack(e + "h", 1)
    return b

def stl_ascii(pts, faces):
    s = "solid seed\n"
    for f in faces:
        s += " facet normal 0 0 0\n  outer loop\n" + "".join(
            "   vertex %g %g %g\n" % pts[i] for i in f) + "  endloop\n endfacet\n"
    return (s + "endsolid seed\n").encode()

def stl_binary(pts, faces):
    b = b"binary seed".ljust(80, b"\0") + struct.pack("<I", len(faces))
    for f in faces:
        b += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *pts[i]) for i in f) + b"\0\0"
    return b

def write(target, name, data):
    d = os.path.join(root, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as fh:
        fh.write(data)

shutil.rmtree(root, ignore_errors=True)
B = box()
L = lprism()
quadbox = (B[0], [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)])
for name, mesh in (("tet", TET), ("box", B), ("quadbox", quadbox), ("lprism", L[:2])):
    write("off", name + ".off", off(*mesh))
    write("obj", name + ".obj", obj(*mesh, style=0))
    write("ply", name + "-ascii.ply", ply_ascii(*mesh))
    write("ply", name + "-le.ply", ply_binary(*mesh))
    write("stl", name + "-ascii.stl", stl_ascii(mesh[0], [f[:3] for f in mesh[1]]))
    write("stl", name + "-binary.stl", stl_binary(mesh[0], [f[:3] for f in mesh[1]]))
write("off", "box-coff.off", off(*B, header="COFF", extra=" 255 0 0 255"))
write("off", "box-noff.off", off(*B, header="NOFF", extra=" 0 0 1"))
write("obj", "box-vtn.obj", obj(*B, style=1))
write("obj", "box-vn.obj", obj(*B, style=2))
write("obj", "box-relative.obj", obj(*B, style=3))
write("ply", "box-be-double.ply", ply_binary(*B, big=True, double=True))
write("seg", "plain.seg", b"0\n0\n1\n2\n1\n")
write("seg", "crlf.seg", b" 3\r\n\t-4 \r\n2147483647\r\n-2147483648")
write("seg", "trailing.seg", b"5\n6\n\n\n")
write("decompose", "tet", off(*TET))
write("decompose", "box", off(*B) + b"\0\x00" + bytes([0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5]))
write("decompose", "lprism", off(*L[:2]) + b"\0\x00" + bytes(L[2]))
write("decompose", "lprism-free", off(*L[:2]) + b"\0\x01" + bytes(L[2]))
write("decompose", "lprism-nosmooth", off(*L[:2]) + b"\0\x06" + bytes(L[2]))
two = (B[0] + [(x + 2, y, z) for x, y, z in B[0]], B[1] + [tuple(i + 8 for i in f) for f in B[1]])
write("decompose", "two-boxes", off(*two) + b"\0\x00" + bytes([0] * 12 + [1] * 12))
# Seeds for the local repair: each defect it mends once, on the box.
write("repair", "box-open.off", off(B[0], B[1][:-1]))
write("repair", "box-duplicate-face.off", off(B[0], B[1] + [B[1][0]]))
write("repair", "box-degenerate-face.off", off(B[0], B[1] + [(0, 1, 1)]))
overlap = (B[0] + [(x + 0.5, y + 0.5, z + 0.5) for x, y, z in B[0]], B[1] + [tuple(i + 8 for i in f) for f in B[1]])
write("repair", "boxes-overlapping.off", off(*overlap))
write("repair", "lprism-open.off", off(L[0], L[1][1:]))
