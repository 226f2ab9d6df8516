#!/usr/bin/env python3
"""Writes cases.json for the polished-teapot references of docs/validation.md
("Specular occlusion") and renders each case with Mitsuba 3
(../shared/tools/mitsuba/render_case.py).

Two polished teapots and a glossy red one. The Newell teapot
(../shared/data/mesh/teapot_newell.obj) in polished silver
(Cook-Torrance, Schlick F0 = (0.95, 0.93, 0.88), Beckmann m = 0.05, the issue's
near-mirror metal) under a sunset (venice_sunset) and a lamp-lit interior
(royal_esplanade), seen from the camera of the shared case s6, full interreflection
(max_depth 16): the spout, handle and lid reflect in the body, and the body occludes
their reflections of the sky.

    python3 make_cases.py                  # cases.json only
    python3 make_cases.py --render [--spp N] [--only NAME]
Run with the Mitsuba venv's python (../shared/tools/mitsuba/README.md).
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from reference_cases import write_and_render  # noqa: E402

MAPS = [('venice_sunset_1k', 0.0), ('royal_esplanade_1k', 90.0)]


def cases():
    out = []
    for m, rot in MAPS:
        out.append({
            'name': f'polished_teapot_{m}',
            'env': f'../../../../shared/data/hdr/{m}.hdr',
            'env_latlong_rows': 'poles',
            'env_rotation_deg': rot,
            'object': {'type': 'mesh', 'path': '../../../../shared/data/mesh/teapot_newell.obj'},
            'material': {'type': 'cooktorrance', 'm': 0.05, 'f0': [0.95, 0.93, 0.88]},
            'camera': {'type': 'perspective', 'origin': [0, 0.8, 4.5], 'target': [0, 0, 0],
                       'up': [0, 1, 0], 'fov_deg': 35},
            'width': 192, 'height': 192,
            'max_depth': 16,
            'spp': 1024,
            'reference': f'polished_teapot_{m}.exr'.replace('_1k', ''),
            'scattering': 'single',
        })
    # A glossy dielectric-coated teapot (the paper's model: red Lambert + white
    # Cook-Torrance lobe), whose occluded reflections see its dark diffuse body.
    out.append({
        'name': 'glossy_red_teapot_venice_sunset_1k',
        'env': '../../../../shared/data/hdr/venice_sunset_1k.hdr',
        'env_latlong_rows': 'poles',
        'env_rotation_deg': 0.0,
        'object': {'type': 'mesh', 'path': '../../../../shared/data/mesh/teapot_newell.obj'},
        'material': {'type': 'paper', 'kd': [0.6, 0.08, 0.05], 'ks': 0.5, 'm': 0.08,
                     'f0': [0.04, 0.04, 0.04]},
        'camera': {'type': 'perspective', 'origin': [0, 0.8, 4.5], 'target': [0, 0, 0],
                   'up': [0, 1, 0], 'fov_deg': 35},
        'width': 192, 'height': 192,
        'max_depth': 16,
        'spp': 1024,
        'reference': 'glossy_red_teapot_venice_sunset.exr',
        'scattering': 'single',
    })
    return out


if __name__ == '__main__':
    write_and_render(
        HERE, cases(),
        {'version': 1, 'note': 'docs/validation.md, "Specular occlusion"; made by make_cases.py'},
        default_spp=1024)
