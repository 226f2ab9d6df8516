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
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from reference_cases import SHARED, brightest_direction_deg, write_and_render  # noqa: E402

MAPS = ['royal_esplanade_1k', 'venice_sunset_1k', 'spruit_sunrise_1k']
ROUGHNESS = [0.02, 0.05, 0.1, 0.3, 0.5, 0.8]
SILVER = [0.95, 0.93, 0.88]


def cases():
    out = []
    for m in MAPS:
        env = os.path.join(SHARED, 'data/hdr', m + '.hdr')
        phi, theta = brightest_direction_deg(env)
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


if __name__ == '__main__':
    write_and_render(HERE, cases(), {'made_by': 'make_cases.py (Mitsuba 3, render_case.py)'})
