#!/usr/bin/env python3
"""Writes cases.json for the light-between-objects references of docs/validation.md
("Light between objects") and renders each case with Mitsuba 3
(../shared/tools/mitsuba/render_case.py), full interreflection (max_depth 16):

- a near-mirror silver sphere on a lit ground under moonless_golf's sun (the ground and
  its shadow in the mirror);
- glass and chrome balls beside the glossy red teapot on a ground under venice_sunset
  (each ball shows the teapot and the other ball, reflected and refracted);
- a red sphere next to a white one on a ground under moonless_golf (colour bleeding onto
  the white sphere and the ground);
- the paper scene: the polished teapot and three glass balls of `glint render --scene
  paper` (glint-scene builtin.rs: materials, positions, camera) with the shared Newell
  teapot (paper_teapot.obj: ../shared/data/mesh/teapot_newell.obj moved as builtin.rs
  moves its own tessellation) under venice_sunset.

    python3 make_cases.py                  # cases.json and paper_teapot.obj
    python3 make_cases.py --render [--spp N] [--only NAME]
Run with the Mitsuba venv's python (../shared/tools/mitsuba/README.md).
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from reference_cases import SHARED, brightest_direction_deg, write_and_render  # noqa: E402

GROUND_Y = -0.489583
# builtin.rs: FLOOR, the teapot's offset, the balls (x, z, radius), the camera.
PAPER_FLOOR = -0.49
PAPER_TEAPOT_OFFSET = (-0.55, 0.0, -0.2)
PAPER_BALLS = [(0.95, -0.1, 0.42), (0.55, 0.75, 0.24), (1.45, 0.7, 0.16)]
TEAPOT = os.path.join(SHARED, 'data/mesh/teapot_newell.obj')

SILVER = [0.95, 0.93, 0.88]
RED_TEAPOT = {'type': 'paper', 'kd': [0.6, 0.08, 0.05], 'ks': 0.5, 'm': 0.08, 'f0': [0.04, 0.04, 0.04]}
PAPER_TEAPOT = {'type': 'paper', 'kd': [0.08, 0.08, 0.08], 'ks': 1.0, 'm': 0.08, 'f0': SILVER}
GLASS = {'type': 'dielectric', 'ior': 1.5}


def write_paper_teapot():
    """paper_teapot.obj: the shared teapot with its lowest point on the paper scene's floor,
    moved by builtin.rs's offset."""
    with open(TEAPOT) as f:
        lines = f.read().splitlines()
    ys = [float(l.split()[2]) for l in lines if l.startswith('v ')]
    dy = PAPER_FLOOR - min(ys)
    ox, oy, oz = PAPER_TEAPOT_OFFSET
    out = ['# ../shared/data/mesh/teapot_newell.obj resting on y = %g, moved by (%g, %g, %g) '
           '(make_cases.py)' % (PAPER_FLOOR, ox, oy, oz)]
    for l in lines:
        if l.startswith('v '):
            x, y, z = map(float, l.split()[1:4])
            out.append('v %.6f %.6f %.6f' % (x + ox, y + oy + dy, z + oz))
        elif not l.startswith('#'):
            out.append(l)
    with open(os.path.join(HERE, 'paper_teapot.obj'), 'w') as f:
        f.write('\n'.join(out) + '\n')


def ground():
    return {'type': 'mesh', 'path': '../ground/ground_grid64.obj',
            'material': {'type': 'diffuse', 'albedo': [0.5, 0.5, 0.5]}}


def sphere(x, z, r, material, floor=GROUND_Y):
    return {'type': 'sphere', 'center': [x, floor + r, z], 'radius': r, 'material': material}


def case(name, m, objects, camera, width=256, height=192, sun_azimuth=None):
    env = os.path.join(SHARED, 'data/hdr', m + '.hdr')
    rot = 0.0
    if sun_azimuth is not None:
        rot = round((brightest_direction_deg(env)[0] - sun_azimuth) % 360.0, 4)
    return {
        'name': name,
        'env': f'../../../../shared/data/hdr/{m}.hdr',
        'env_latlong_rows': 'poles',
        'env_rotation_deg': rot,
        'objects': objects,
        'camera': camera,
        'width': width, 'height': height,
        'max_depth': 16,
        'spp': 1024,
        'reference': name + '.exr',
        'scattering': 'single',
    }


def cases():
    look = lambda o, t, fov=40: {'type': 'perspective', 'origin': o, 'target': t, 'up': [0, 1, 0],
                                 'fov_deg': fov}
    return [
        case('mirror_sphere_on_ground', 'moonless_golf_1k',
             [sphere(0.0, 0.0, 0.6, {'type': 'cooktorrance', 'm': 0.02, 'f0': SILVER}), ground()],
             look([0, 1.3, 4.2], [0, 0.0, 0]), sun_azimuth=135.0),
        case('glass_chrome_red_teapot', 'venice_sunset_1k',
             [{'type': 'mesh', 'path': '../../../../shared/data/mesh/teapot_newell.obj',
               'material': RED_TEAPOT},
              sphere(1.45, 0.35, 0.42, {'type': 'cooktorrance', 'm': 0.03, 'f0': SILVER}),
              sphere(-1.5, 0.45, 0.42, GLASS),
              ground()],
             look([0, 1.3, 5.2], [0, 0.0, 0]), width=288, height=160),
        case('red_white_on_ground', 'moonless_golf_1k',
             [sphere(-0.55, 0.0, 0.5, {'type': 'diffuse', 'albedo': [0.8, 0.1, 0.1]}),
              sphere(0.55, 0.0, 0.5, {'type': 'diffuse', 'albedo': [0.8, 0.8, 0.8]}),
              ground()],
             look([0, 1.2, 4.0], [0, 0.0, 0]), sun_azimuth=135.0),
        case('paper_scene', 'venice_sunset_1k',
             [{'type': 'mesh', 'path': 'paper_teapot.obj', 'material': PAPER_TEAPOT}]
             + [sphere(x, z, r, GLASS, floor=PAPER_FLOOR) for (x, z, r) in PAPER_BALLS],
             look([0.15, 1.0, 4.4], [0.2, -0.1, 0.1]), width=288, height=162),
    ]


if __name__ == '__main__':
    write_and_render(
        HERE, cases(),
        {'version': 1, 'note': 'docs/validation.md, "Light between objects"; made by make_cases.py'},
        before=write_paper_teapot)
