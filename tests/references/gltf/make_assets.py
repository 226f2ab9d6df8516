#!/usr/bin/env python3
"""Writes the glTF test assets of tests/references/gltf (standard library only, so that
it runs anywhere): `spheres.glb`, a 5 x 5 grid of UV spheres, metallic 0 ... 1 down the
rows and roughness 0.1 ... 1 across the columns, one material each (factors only), the
base colour (0.9, 0.5, 0.3); unit radius, centres 2.5 apart in the XY plane, facing +Z;
and `sphere.obj`, the same sphere mesh for the Mitsuba references (render_reference.py).

    python3 tests/references/gltf/make_assets.py
"""
import json
import math
import struct
import zlib
from pathlib import Path

HERE = Path(__file__).resolve().parent


def uv_sphere(stacks=48, slices=96):
    """Positions, normals, TEXCOORD_0 and u16 indices of a unit UV sphere (+Y poles)."""
    pos, nrm, uv, idx = [], [], [], []
    for i in range(stacks + 1):
        v = i / stacks
        theta = math.pi * v
        for j in range(slices + 1):
            u = j / slices
            phi = 2.0 * math.pi * u
            d = (math.sin(phi) * math.sin(theta), math.cos(theta), -math.cos(phi) * math.sin(theta))
            pos.append(d)
            nrm.append(d)
            uv.append((u, v))
    row = slices + 1
    for i in range(stacks):
        for j in range(slices):
            a, b = i * row + j, i * row + j + 1
            c, d = (i + 1) * row + j, (i + 1) * row + j + 1
            # Counter-clockwise seen from outside (glTF's front faces; j runs to +x
            # seen from -z, i downwards).
            if i > 0:
                idx += [a, b, c]
            if i < stacks - 1:
                idx += [b, d, c]
    return pos, nrm, uv, idx


def pad4(b, fill=b"\0"):
    return b + fill * ((4 - len(b) % 4) % 4)


def write_glb(path, doc, binary):
    js = pad4(json.dumps(doc, separators=(",", ":")).encode(), b" ")
    binary = pad4(binary)
    total = 12 + 8 + len(js) + 8 + len(binary)
    out = struct.pack("<4sII", b"glTF", 2, total)
    out += struct.pack("<I4s", len(js), b"JSON") + js
    out += struct.pack("<I4s", len(binary), b"BIN\0") + binary
    path.write_bytes(out)


def write_obj(name, title, pos, nrm, idx, uv=None):
    """A mesh as OBJ for Mitsuba, with texture coordinates where `uv` is given (v flipped:
    OBJ's v runs up, glTF's down)."""
    lines = [f"# glint tests/references/gltf/make_assets.py: {title}"]
    lines += [f"v {p[0]:.9g} {p[1]:.9g} {p[2]:.9g}" for p in pos]
    if uv is not None:
        lines += [f"vt {t[0]:.9g} {1.0 - t[1]:.9g}" for t in uv]
    lines += [f"vn {n[0]:.9g} {n[1]:.9g} {n[2]:.9g}" for n in nrm]
    for k in range(0, len(idx), 3):
        a, b, c = (i + 1 for i in idx[k:k + 3])
        if uv is None:
            lines.append(f"f {a}//{a} {b}//{b} {c}//{c}")
        else:
            lines.append(f"f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}")
    (HERE / name).write_text("\n".join(lines) + "\n")


def mesh_buffers(pos, nrm, uv, idx):
    """The buffer bytes of a mesh (f32 positions, normals, TEXCOORD_0; u16 indices), its
    buffer views 0-3 and accessors 0-3."""
    n = len(pos)
    blob = b"".join(struct.pack("<3f", *p) for p in pos)
    blob += b"".join(struct.pack("<3f", *p) for p in nrm)
    blob += b"".join(struct.pack("<2f", *t) for t in uv)
    blob += b"".join(struct.pack("<H", i) for i in idx)
    views = [
        {"buffer": 0, "byteOffset": 0, "byteLength": 12 * n},
        {"buffer": 0, "byteOffset": 12 * n, "byteLength": 12 * n},
        {"buffer": 0, "byteOffset": 24 * n, "byteLength": 8 * n},
        {"buffer": 0, "byteOffset": 32 * n, "byteLength": 2 * len(idx)},
    ]
    accessors = [
        {"bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3",
         "min": [-1.0, -1.0, -1.0], "max": [1.0, 1.0, 1.0]},
        {"bufferView": 1, "componentType": 5126, "count": n, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5126, "count": n, "type": "VEC2"},
        {"bufferView": 3, "componentType": 5123, "count": len(idx), "type": "SCALAR"},
    ]
    return blob, views, accessors


def spheres():
    pos, nrm, uv, idx = uv_sphere()
    # The same sphere as OBJ (Mitsuba's reference scenes place it 25 times).
    write_obj("sphere.obj", "the unit UV sphere of spheres.glb", pos, nrm, idx)
    blob, views, accessors = mesh_buffers(pos, nrm, uv, idx)
    materials, meshes, nodes = [], [], []
    for r in range(5):
        metallic = r / 4.0
        for c in range(5):
            roughness = 0.1 + 0.9 * c / 4.0
            k = len(materials)
            materials.append({
                "name": f"metallic {metallic:.2f} roughness {roughness:.3f}",
                "pbrMetallicRoughness": {
                    "baseColorFactor": [0.9, 0.5, 0.3, 1.0],
                    "metallicFactor": metallic,
                    "roughnessFactor": roughness,
                },
            })
            meshes.append({"primitives": [{
                "attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                "indices": 3, "material": k}]})
            nodes.append({"mesh": k, "translation": [2.5 * (c - 2), 2.5 * (2 - r), 0.0]})
    doc = {
        "asset": {"version": "2.0", "generator": "glint tests/references/gltf/make_assets.py"},
        "scene": 0,
        "scenes": [{"nodes": list(range(len(nodes)))}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "buffers": [{"byteLength": len(pad4(blob))}],
        "bufferViews": views,
        "accessors": accessors,
    }
    write_glb(HERE / "spheres.glb", doc, blob)


def png(w, h, texel):
    """An 8-bit RGB PNG of texel(i, j) -> (r, g, b), row 0 at the top."""
    rows = b"".join(b"\0" + b"".join(bytes(texel(i, j)) for i in range(w)) for j in range(h))
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b""))


def base_texel(i, j):
    """A 16 x 8 checker of two colours (sRGB codes)."""
    return (230, 90, 40) if (i + j) % 2 == 0 else (40, 120, 210)


def mr_texel(i, j):
    """16 x 8 stripes along u: roughness (G) 0.15 ... 0.9 and metallic (B) 0 or 1 by turns."""
    rough = 0.15 + 0.75 * (i % 4) / 3.0
    metal = 255 if (i // 4) % 2 == 1 else 0
    return (255, round(rough * 255), metal)


def textured():
    """`textured.glb`: one unit UV sphere with a checker base colour and metallic-roughness
    stripes (16 x 8 texels, nearest magnification so that texels stay sharp), and the PNGs
    and OBJ (with texture coordinates, v flipped as OBJ's v runs up) the Mitsuba reference
    reads."""
    pos, nrm, uv, idx = uv_sphere()
    base_png, mr_png = png(16, 8, base_texel), png(16, 8, mr_texel)
    (HERE / "textured_base.png").write_bytes(base_png)
    (HERE / "textured_mr.png").write_bytes(mr_png)
    write_obj("textured_sphere.obj", "the textured sphere of textured.glb", pos, nrm, idx, uv)
    blob, views, accessors = mesh_buffers(pos, nrm, uv, idx)
    blob = pad4(blob)
    b0 = len(blob)
    blob = pad4(blob + base_png)
    b1 = len(blob)
    blob = pad4(blob + mr_png)
    views += [
        {"buffer": 0, "byteOffset": b0, "byteLength": len(base_png)},
        {"buffer": 0, "byteOffset": b1, "byteLength": len(mr_png)},
    ]
    doc = {
        "asset": {"version": "2.0", "generator": "glint tests/references/gltf/make_assets.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{
            "attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
            "indices": 3, "material": 0}]}],
        "materials": [{
            "name": "checker and stripes",
            "pbrMetallicRoughness": {
                "baseColorTexture": {"index": 0},
                "metallicRoughnessTexture": {"index": 1},
            },
        }],
        "samplers": [{"magFilter": 9728, "minFilter": 9728}],
        "textures": [{"source": 0, "sampler": 0}, {"source": 1, "sampler": 0}],
        "images": [{"bufferView": 4, "mimeType": "image/png"},
                   {"bufferView": 5, "mimeType": "image/png"}],
        "buffers": [{"byteLength": len(blob)}],
        "bufferViews": views,
        "accessors": accessors,
    }
    write_glb(HERE / "textured.glb", doc, blob)


if __name__ == "__main__":
    spheres()
    textured()
