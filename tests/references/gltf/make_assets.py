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


def grid_quad(n=16, half=6.0):
    """Positions, normals, TEXCOORD_0 and u16 indices of a square n x n grid on y = 0
    facing +Y (counter-clockwise seen from above)."""
    pos, nrm, uv, idx = [], [], [], []
    for i in range(n + 1):
        for j in range(n + 1):
            x, z = -half + 2 * half * j / n, -half + 2 * half * i / n
            pos.append((x, 0.0, z))
            nrm.append((0.0, 1.0, 0.0))
            uv.append((j / n, i / n))
    for i in range(n):
        for j in range(n):
            a, b = i * (n + 1) + j, i * (n + 1) + j + 1
            c, d = a + n + 1, b + n + 1
            idx += [a, c, b, b, c, d]
    return pos, nrm, uv, idx


def lamps():
    """`lamps.glb`: a grey diffuse ball (radius 0.6, centre 0.9 above the ground) on a 12 x
    12 grey ground, lit by a KHR_lights_punctual point light and a spot light that both cast
    its shadow on the ground, seen by the file's perspective camera; and `dark.hdr`, a dim
    uniform environment (0.01) that leaves the lamps nearly all the light."""
    ball = uv_sphere(24, 48)
    ball = ([(0.6 * x, 0.6 * y + 0.9, 0.6 * z) for x, y, z in ball[0]], ball[1], ball[2], ball[3])
    ground = grid_quad()
    blob = b""
    views, accessors, meshes = [], [], []
    for k, (pos, nrm, uv, idx) in enumerate([ground, ball]):
        part, v, a = mesh_buffers(pos, nrm, uv, idx)
        base = len(blob)
        for view in v:
            view["byteOffset"] += base
        lo = [min(p[c] for p in pos) for c in range(3)]
        hi = [max(p[c] for p in pos) for c in range(3)]
        a[0]["min"], a[0]["max"] = lo, hi
        for acc in a:
            acc["bufferView"] += len(views)
        meshes.append({"primitives": [{
            "attributes": {"POSITION": len(accessors), "NORMAL": len(accessors) + 1,
                           "TEXCOORD_0": len(accessors) + 2},
            "indices": len(accessors) + 3, "material": k}]})
        views += v
        accessors += a
        blob = pad4(blob + part)
    s45 = math.sqrt(0.5)
    tilt = math.radians(-28.0) / 2
    doc = {
        "asset": {"version": "2.0", "generator": "glint tests/references/gltf/make_assets.py"},
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"type": "point", "color": [1.0, 0.9, 0.8], "intensity": 12.0},
            {"type": "spot", "color": [0.8, 0.9, 1.0], "intensity": 30.0,
             "spot": {"innerConeAngle": 0.3, "outerConeAngle": 0.6}},
        ]}},
        "scene": 0,
        "scenes": [{"nodes": [0, 1, 2, 3, 4]}],
        "nodes": [
            {"mesh": 0, "name": "ground"},
            {"mesh": 1, "name": "ball"},
            {"name": "point light", "translation": [-1.6, 2.4, 0.6],
             "extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"name": "spot light", "translation": [1.2, 3.2, -0.4],
             "rotation": [-s45, 0.0, 0.0, s45],
             "extensions": {"KHR_lights_punctual": {"light": 1}}},
            {"name": "camera", "camera": 0, "translation": [0.0, 3.2, 6.0],
             "rotation": [math.sin(tilt), 0.0, 0.0, math.cos(tilt)]},
        ],
        "cameras": [{"type": "perspective",
                     "perspective": {"yfov": 0.75, "aspectRatio": 4 / 3, "znear": 0.05}}],
        "meshes": meshes,
        "materials": [
            {"name": "ground", "pbrMetallicRoughness": {
                "baseColorFactor": [0.6, 0.6, 0.6, 1.0], "metallicFactor": 0.0,
                "roughnessFactor": 1.0}},
            {"name": "ball", "pbrMetallicRoughness": {
                "baseColorFactor": [0.3, 0.3, 0.3, 1.0], "metallicFactor": 0.0,
                "roughnessFactor": 1.0}},
        ],
        "buffers": [{"byteLength": len(blob)}],
        "bufferViews": views,
        "accessors": accessors,
    }
    write_glb(HERE / "lamps.glb", doc, blob)
    # A 16 x 8 Radiance map of radiance 0.01 (flat scanlines of RGBE texels).
    m, e = math.frexp(0.01)
    texel = bytes([int(m * 256)] * 3 + [e + 128])
    header = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8 +X 16\n"
    (HERE / "dark.hdr").write_bytes(header + texel * 16 * 8)


if __name__ == "__main__":
    spheres()
    textured()
    lamps()
