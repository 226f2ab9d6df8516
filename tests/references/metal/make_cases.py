#!/usr/bin/env python3
"""Writes cases.json for the metal-sphere references of docs/validation.md ("Specular
accuracy") and renders each case with Mitsuba 3 (../shared/tools/mitsuba/render_case.py).

Spheres of polished to rough metal (the paper's Cook-Torrance: Schlick F, Beckmann D,
Cook-Torrance G) at m in {0.02, 0.05, 0.1, 0.3, 0.5, 0.8}, under three shared maps, each
with the map's brightest source placed straight behind the sphere (the camera looks at it:
grazing reflections at the silhouette) and straight behind the camera (in front of the
sphere). The brightest source is the map's brightest texel (rows on the poles, as Mitsuba
reads them); rotating the map by its azimuth phi about +Y puts it at phi = 0, world -Z
(glint: R_y(a) g(phi) = g(phi - a)).

    python3 make_cases.py                  # cases.json only (needs numpy + mitsuba for the
                                           # brightest texel)
    python3 make_cases.py --render [--spp N] [--only NAME]   # and the references
Run with the Mitsuba venv's python (../shared/tools/mitsuba/README.md).
"""
import argparse
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.path.normpath(os.path.join(HERE, '../../../../shared'))
MAPS = ['royal_esplanade_1k', 'venice_sunset_1k', 'spruit_sunrise_1k']
ROUGHNESS = [0.02, 0.05, 0.1, 0.3, 0.5, 0.8]
SILVER = [0.95, 0.93, 0.88]


def brightest_azimuth_deg(path):
    import mitsuba as mi
    import numpy as np
    mi.set_variant('scalar_rgb')
    a = np.array(mi.Bitmap(path)).astype(np.float64)[:, :, :3]
    lum = 0.2126 * a[:, :, 0] + 0.7152 * a[:, :, 1] + 0.0722 * a[:, :, 2]
    j, i = np.unravel_index(np.argmax(lum), lum.shape)
    h, w = lum.shape
    u = (i + 0.5) / w
    v = j / (h - 1)
    return 360.0 * u, math.degrees(math.pi * v)


def cases():
    out = []
    for m in MAPS:
        env = os.path.join(SHARED, 'data/hdr', m + '.hdr')
        phi, theta = brightest_azimuth_deg(env)
        for where, rot in [('behind', phi), ('front', phi - 180.0)]:
            for r in ROUGHNESS:
                out.append({
                    'name': f'metal_m{r}_{m}_{where}',
                    'env': f'../../../../shared/data/hdr/{m}.hdr',
                    'env_latlong_rows': 'poles',
                    'env_rotation_deg': round(rot % 360.0, 4),
                    'object': {'type': 'sphere', 'center': [0, 0, 0], 'radius': 1},
                    'material': {'type': 'cooktorrance', 'm': r, 'f0': SILVER},
                    'camera': {'type': 'orthographic', 'origin': [0, 0, 4], 'target': [0, 0, 0],
                               'up': [0, 1, 0], 'half_width': 1.1},
                    'width': 128, 'height': 128, 'max_depth': 16, 'spp': 1024,
                    'reference': f'metal_m{r}_{m}_{where}.exr',
                    'scattering': 'single',
                    '_source_polar_deg': round(theta, 2),
                })
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--render', action='store_true')
    ap.add_argument('--spp', type=int, default=None)
    ap.add_argument('--only', default=None)
    a = ap.parse_args()
    cs = cases()
    path = os.path.join(HERE, 'cases.json')
    with open(path, 'w') as f:
        json.dump({'cases': cs, 'made_by': 'make_cases.py (Mitsuba 3, render_case.py)'}, f, indent=1)
        f.write('\n')
    if a.render:
        script = os.path.join(SHARED, 'tools/mitsuba/render_case.py')
        for c in cs:
            if a.only and a.only not in c['name']:
                continue
            args = [sys.executable, script, path, c['name'], '-o', os.path.join(HERE, c['reference'])]
            if a.spp:
                args += ['--spp', str(a.spp)]
            print(c['name'], flush=True)
            subprocess.run(args, check=True)


if __name__ == '__main__':
    main()
