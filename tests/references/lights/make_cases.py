#!/usr/bin/env python3
"""Writes cases.json for the light-extraction references of docs/validation.md ("Extracted
lights on every map") and renders each case with Mitsuba 3
(../shared/tools/mitsuba/render_case.py).

The configurations where a map's concentrated sources are not small discs, or the lobe is
not narrow (issue 33): metal spheres under the studio map's rectangular softboxes, under
blouberg_sunrise's broad dawn glow and spruit_sunrise's low sun (behind the sphere:
grazing reflections at the rim), a polished teapot under the dawn glow, glass balls
under moonless_golf's sun (the sun behind the ball is seen through it), and the diffuse
spheres on a ground of tests/references/ground with every bounce. The brightest
texel of each map is placed straight behind the sphere (`behind`: rotation by its azimuth
puts it at world -Z, where the camera looks) or straight behind the camera (`front`), as
tests/references/metal/make_cases.py does.

    python3 make_cases.py                  # cases.json only (needs numpy + mitsuba)
    python3 make_cases.py --render [--spp N] [--only NAME]   # and the references
Run with the Mitsuba venv's python (../shared/tools/mitsuba/README.md).
"""
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from reference_cases import SHARED, brightest_direction_deg, write_and_render  # noqa: E402

SILVER = [0.95, 0.93, 0.88]
GOLD = [1.0, 0.78, 0.34]
SPHERE_CAMERA = {'type': 'orthographic', 'origin': [0, 0, 4], 'target': [0, 0, 0],
                 'up': [0, 1, 0], 'half_width': 1.1}
TEAPOT_CAMERA = {'type': 'perspective', 'origin': [0, 0.8, 4.5], 'target': [0, 0, 0],
                 'up': [0, 1, 0], 'fov_deg': 35}

# (name, map, where, material, spp)
SPHERES = [
    ('silver_m0.02_studio_front', 'polyhaven_studio', 'front', ('cooktorrance', 0.02, SILVER), 1024),
    ('silver_m0.12_studio_front', 'polyhaven_studio', 'front', ('cooktorrance', 0.12, SILVER), 1024),
    ('silver_m0.3_studio_front', 'polyhaven_studio', 'front', ('cooktorrance', 0.3, SILVER), 1024),
    ('silver_m0.02_studio_behind', 'polyhaven_studio', 'behind', ('cooktorrance', 0.02, SILVER), 1024),
    ('silver_m0.12_blouberg_front', 'blouberg_sunrise_2_1k', 'front', ('cooktorrance', 0.12, SILVER), 1024),
    ('silver_m0.5_blouberg_behind', 'blouberg_sunrise_2_1k', 'behind', ('cooktorrance', 0.5, SILVER), 1024),
    ('gold_m0.3_blouberg_behind', 'blouberg_sunrise_2_1k', 'behind', ('cooktorrance', 0.3, GOLD), 1024),
    ('gold_m0.3_spruit_behind', 'spruit_sunrise_1k', 'behind', ('cooktorrance', 0.3, GOLD), 1024),
    ('glass_1.33_moonless_golf_behind', 'moonless_golf_1k', 'behind', ('dielectric', 1.33), 2048),
    ('glass_1.5_moonless_golf_front', 'moonless_golf_1k', 'front', ('dielectric', 1.5), 2048),
]


def material(spec):
    if spec[0] == 'dielectric':
        return {'type': 'dielectric', 'ior': spec[1]}
    return {'type': spec[0], 'm': spec[1], 'f0': spec[2]}


def cases():
    out = []
    azimuth = {}
    for name, m, where, mat, spp in SPHERES:
        if m not in azimuth:
            azimuth[m] = brightest_direction_deg(os.path.join(SHARED, 'data/hdr', m + '.hdr'))
        phi, theta = azimuth[m]
        rot = phi if where == 'behind' else phi - 180.0
        out.append({
            'name': name,
            'env': f'../../../../shared/data/hdr/{m}.hdr',
            'env_latlong_rows': 'poles',
            'env_rotation_deg': round(rot % 360.0, 4),
            'object': {'type': 'sphere', 'center': [0, 0, 0], 'radius': 1},
            'material': material(mat),
            'camera': SPHERE_CAMERA,
            'width': 128, 'height': 128, 'max_depth': 16, 'spp': spp,
            'reference': f'{name}.exr',
            'scattering': 'single',
            '_source_polar_deg': round(theta, 2),
        })
    # The polished teapot under the dawn glow, the glow facing the camera's side.
    m = 'blouberg_sunrise_2_1k'
    phi, _ = azimuth[m]
    out.append({
        'name': 'polished_teapot_m0.12_blouberg',
        'env': f'../../../../shared/data/hdr/{m}.hdr',
        'env_latlong_rows': 'poles',
        'env_rotation_deg': round((phi - 150.0) % 360.0, 4),
        'object': {'type': 'mesh', 'path': '../../../../shared/data/mesh/teapot_newell.obj'},
        'material': {'type': 'cooktorrance', 'm': 0.12, 'f0': SILVER},
        'camera': TEAPOT_CAMERA,
        'width': 160, 'height': 160, 'max_depth': 16, 'spp': 1024,
        'reference': 'polished_teapot_m0.12_blouberg.exr',
        'scattering': 'single',
    })
    # Diffuse spheres on a ground with every bounce (the ground references of
    # tests/references/ground are direct light only): their undersides see the lit
    # ground, not the map's lower half.
    ground_cases = json.load(open(os.path.join(HERE, '../ground/cases.json')))['cases']
    for m in ['royal_esplanade_1k', 'moonless_golf_1k']:
        base = next(c for c in ground_cases if c['name'] == f'ground_spheres_{m}')
        c = json.loads(json.dumps(base))
        for o in c['objects']:
            if o['type'] == 'mesh':
                o['path'] = '../ground/ground_grid64.obj'
        c.update({'name': f'ground_spheres_{m}_bounces', 'max_depth': 16, 'spp': 2048,
                  'reference': f'ground_spheres_{m}_bounces.exr'.replace('_1k', '')})
        out.append(c)
    return out


if __name__ == '__main__':
    write_and_render(HERE, cases(), {'made_by': 'make_cases.py (Mitsuba 3, render_case.py)'})
