"""What the make_cases.py scripts of tests/references share: the direction of a map's
brightest texel as Mitsuba reads the map (rows on the poles), and the command line that
writes a cases.json and renders its references with Mitsuba 3
(../../../shared/tools/mitsuba/render_case.py).

    python3 make_cases.py                                   # cases.json only
    python3 make_cases.py --render [--spp N] [--only TEXT]  # and the references
                                                            # (the cases whose name
                                                            # contains TEXT)
Run with the Mitsuba venv's python (../../../shared/tools/mitsuba/README.md).
"""
import argparse
import json
import math
import os
import subprocess
import sys

SHARED = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                       '../../../shared'))


def brightest_direction_deg(path):
    """(azimuth, polar angle) in degrees of the brightest texel (luminance) of the lat-long
    map at `path`: u = (i + 0.5)/W, v = j/(H - 1) as Mitsuba places rows."""
    import mitsuba as mi
    import numpy as np
    mi.set_variant('scalar_rgb')
    a = np.array(mi.Bitmap(path)).astype(np.float64)[:, :, :3]
    lum = 0.2126 * a[:, :, 0] + 0.7152 * a[:, :, 1] + 0.0722 * a[:, :, 2]
    j, i = np.unravel_index(np.argmax(lum), lum.shape)
    h, w = lum.shape
    return 360.0 * (i + 0.5) / w, math.degrees(math.pi * j / (h - 1))


def write_and_render(here, cases, header, default_spp=None, before=None):
    """Parses the command line; writes `here`/cases.json ({**header, 'cases': cases}) and,
    with --render, each case's reference EXR (its `reference`) at --spp, else
    `default_spp`, else the case's spp. `before` runs first (files the cases need)."""
    ap = argparse.ArgumentParser()
    ap.add_argument('--render', action='store_true')
    ap.add_argument('--spp', type=int, default=default_spp)
    ap.add_argument('--only', default=None)
    a = ap.parse_args()
    if before:
        before()
    path = os.path.join(here, 'cases.json')
    with open(path, 'w') as f:
        json.dump({**header, 'cases': cases}, f, indent=1)
        f.write('\n')
    if not a.render:
        return
    tool = os.path.join(SHARED, 'tools/mitsuba/render_case.py')
    for c in cases:
        if a.only and a.only not in c['name']:
            continue
        args = [sys.executable, tool, path, c['name'], '-o', os.path.join(here, c['reference'])]
        if a.spp:
            args += ['--spp', str(a.spp)]
        print(c['name'], flush=True)
        subprocess.run(args, check=True)
