#!/usr/bin/env python3
"""Writes cases.json for the ground-plane references of docs/validation.md ("Extracted
lights and shadows") and renders each case with Mitsuba 3
(../shared/tools/mitsuba/render_case.py).

A diffuse teapot and three diffuse spheres standing on the shared ground plane
(../shared/data/mesh/ground_12x12.obj, y = -0.489583), direct lighting only (max_depth 2:
shadowed, no interreflection), under a sunny map (moonless_golf) and a lamp-lit interior
(royal_esplanade). Each map is rotated so that its brightest texel lies at world azimuth
135 degrees (front right of the camera, 40 degrees above... whatever its elevation is), so
the shadows fall back and to the left, in view.

    python3 make_cases.py                  # cases.json only (needs numpy + mitsuba)
    python3 make_cases.py --render [--spp N] [--only NAME]
Run with the Mitsuba venv's python (../shared/tools/mitsuba/README.md).
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from reference_cases import SHARED, brightest_direction_deg, write_and_render  # noqa: E402

MAPS = ['moonless_golf_1k', 'royal_esplanade_1k']
GROUND_Y = -0.489583
SUN_AZIMUTH = 135.0


GRID = 64


def write_ground_grid():
    """ground_grid64.obj: the plane of ../shared/data/mesh/ground_12x12.obj (12 x 12 at
    y = GROUND_Y, normal +Y) as a 64 x 64 grid, the mesh glint's `ground` entry makes
    (glint-scene ground.rs), so that per-vertex PRT can carry the objects' soft shadow
    on it. The references were rendered with it; the two-triangle file renders alike."""
    lines = ['# 12 x 12 ground at y = %g as a %d x %d grid (make_cases.py)' % (GROUND_Y, GRID, GRID)]
    for j in range(GRID + 1):
        for i in range(GRID + 1):
            lines.append('v %.6f %.6f %.6f' % (-6 + 12 * i / GRID, GROUND_Y, -6 + 12 * j / GRID))
    lines.append('vn 0 1 0')
    at = lambda i, j: j * (GRID + 1) + i + 1
    for j in range(GRID):
        for i in range(GRID):
            lines.append('f %d//1 %d//1 %d//1' % (at(i, j), at(i, j + 1), at(i + 1, j + 1)))
            lines.append('f %d//1 %d//1 %d//1' % (at(i, j), at(i + 1, j + 1), at(i + 1, j)))
    with open(os.path.join(HERE, 'ground_grid64.obj'), 'w') as f:
        f.write('\n'.join(lines) + '\n')


def ground():
    return {'type': 'mesh', 'path': 'ground_grid64.obj',
            'material': {'type': 'diffuse', 'albedo': [0.5, 0.5, 0.5]}}


def sphere(x, z, r, albedo):
    return {'type': 'sphere', 'center': [x, GROUND_Y + r, z], 'radius': r,
            'material': {'type': 'diffuse', 'albedo': albedo}}


SCENES = {
    'teapot': [
        {'type': 'mesh', 'path': '../../../../shared/data/mesh/teapot_newell.obj',
         'material': {'type': 'diffuse', 'albedo': [0.7, 0.7, 0.7]}},
        ground(),
    ],
    'spheres': [
        sphere(-1.2, 0.0, 0.5, [0.8, 0.3, 0.3]),
        sphere(0.2, -0.4, 0.7, [0.7, 0.7, 0.7]),
        sphere(1.3, 0.5, 0.35, [0.3, 0.4, 0.8]),
        ground(),
    ],
}


def cases():
    out = []
    for m in MAPS:
        env = os.path.join(SHARED, 'data/hdr', m + '.hdr')
        phi = brightest_direction_deg(env)[0]
        for name, objects in SCENES.items():
            out.append({
                'name': f'ground_{name}_{m}',
                'env': f'../../../../shared/data/hdr/{m}.hdr',
                'env_latlong_rows': 'poles',
                'env_rotation_deg': round((phi - SUN_AZIMUTH) % 360.0, 4),
                'objects': objects,
                'camera': {'type': 'perspective', 'origin': [0, 2.4, 6.0], 'target': [0, 0.1, 0],
                           'up': [0, 1, 0], 'fov_deg': 42},
                'width': 256, 'height': 192,
                'max_depth': 2,
                'spp': 1024,
                'reference': f'{m}_{name}.exr'.replace('_1k', ''),
                'scattering': 'single',
            })
    return out


if __name__ == '__main__':
    write_and_render(
        HERE, cases(),
        {'version': 1, 'note': 'docs/validation.md, "Extracted lights and shadows"; made by make_cases.py'},
        default_spp=2048, before=write_ground_grid)
