#!/usr/bin/env python3
"""Mitsuba 3 references of glint's glTF assets, with a glTF 2.0 metallic-roughness BSDF
written from the specification (Appendix B) as a Python `mi.BSDF` plugin (`gltfpbr`):

    alpha = roughness^2, D = GGX, V = the height-correlated Smith visibility,
    F_metal = base + (1 - base)(1 - |v.h|)^5, F_dielectric = 0.04 + 0.96 (1 - |v.h|)^5,
    f = (1 - metallic) [(1 - F_dielectric) base/pi + F_dielectric D V] + metallic F_metal D V.

Sampling: with probability p_spec a GGX half vector from D(h) cos(theta_h) (pdf
D cos(theta_h) / (4 |wo.h|)), else a cosine-weighted direction; pdf the mixture, so the
estimator is unbiased for any p_spec. `--check` tests the plugin against an independent
numpy transcription (eval, 1e-5) and its sampling against a numpy quadrature of the
albedo (the sample weights' mean within 4 standard errors).

Cases: `gltf-spheres` of cases.json (spheres.glb: its sphere mesh is written as
sphere.obj beside it by make_assets.py, placed 25 times with the file's materials).
Uses ../../../../shared/tools/mitsuba/reference.py for the variant, the camera, the
render passes and the EXR (R, G, B, SE.*, N.*).

    mitsuba-venv/bin/python tests/references/gltf/render_reference.py --check
    mitsuba-venv/bin/python tests/references/gltf/render_reference.py gltf-spheres --spp 1024 -o tests/references/gltf/spheres.exr
"""
import argparse
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.environ.get('GLINT_SHARED', os.path.join(HERE, '../../../../shared'))
sys.path.insert(0, os.path.join(SHARED, 'tools/mitsuba'))
import reference as ref  # noqa: E402
import numpy as np  # noqa: E402


def register():
    ref.set_variant(None)
    mi, dr = ref.mi, __import__('drjit')

    class GltfBSDF(mi.BSDF):
        def __init__(self, props):
            mi.BSDF.__init__(self, props)
            self.base = mi.Color3f(props.get('base_r', 1.0), props.get('base_g', 1.0),
                                   props.get('base_b', 1.0))
            self.metallic = mi.Float(props.get('metallic', 1.0))
            self.roughness = mi.Float(props.get('roughness', 1.0))
            # Optional textures (Mitsuba bitmaps): base colour (sRGB, decoded by the
            # bitmap) times the factor; metallic-roughness (raw: G roughness, B metal).
            self.base_tex = props.get('base_color_texture', None)
            self.mr_tex = props.get('metallic_roughness_texture', None)
            self.p_spec = float(props.get('p_spec', 0.5))
            self.m_flags = mi.BSDFFlags.DiffuseReflection | mi.BSDFFlags.GlossyReflection | \
                mi.BSDFFlags.FrontSide
            self.m_components = [mi.BSDFFlags.DiffuseReflection | mi.BSDFFlags.FrontSide,
                                 mi.BSDFFlags.GlossyReflection | mi.BSDFFlags.FrontSide]

        def _params(self, si):
            """(base colour, metallic, alpha) at the surface point."""
            base, metallic, rough = mi.Color3f(self.base), mi.Float(self.metallic), \
                mi.Float(self.roughness)
            if self.base_tex is not None:
                base = base * self.base_tex.eval(si)
            if self.mr_tex is not None:
                mr = self.mr_tex.eval(si)
                rough = rough * mr.y
                metallic = metallic * mr.z
            return base, metallic, dr.maximum(dr.square(rough), 1e-4)

        @staticmethod
        def _D(ch, alpha):
            a2 = dr.square(alpha)
            t = dr.square(ch) * (a2 - 1) + 1
            return dr.select(ch > 0, a2 / (dr.pi * dr.square(t)), 0)

        def _f_cos(self, si, wi, wo):
            """(f cos_o, specular pdf, diffuse pdf); wi towards the viewer, wo the light."""
            base, metallic, alpha = self._params(si)
            ci, co = mi.Frame3f.cos_theta(wi), mi.Frame3f.cos_theta(wo)
            h = dr.normalize(wi + wo)
            ch, vh = mi.Frame3f.cos_theta(h), dr.clip(dr.dot(wi, h), 0, 1)
            a2 = dr.square(alpha)
            cis, cos_ = dr.maximum(ci, 1e-12), dr.maximum(co, 1e-12)
            vis = 0.5 / (cos_ * dr.sqrt(cis * cis * (1 - a2) + a2)
                         + cis * dr.sqrt(cos_ * cos_ * (1 - a2) + a2))
            d = self._D(ch, alpha)
            spec = d * vis
            c5 = dr.power(1 - vh, 5)
            f_metal = base + (1 - base) * c5
            f_diel = 0.04 + 0.96 * c5
            dielectric = (1 - f_diel) * base * dr.inv_pi + f_diel * spec
            f = dielectric * (1 - metallic) + f_metal * spec * metallic
            ok = (ci > 0) & (co > 0)
            pdf_s = d * ch / (4 * dr.maximum(dr.abs_dot(wo, h), 1e-12))
            return dr.select(ok, f * co, 0), dr.select(ok, pdf_s, 0), \
                dr.select(ok, co * dr.inv_pi, 0)

        def _pdf_mix(self, pdf_s, pdf_d):
            return self.p_spec * pdf_s + (1 - self.p_spec) * pdf_d

        def sample(self, ctx, si, sample1, sample2, active=True):
            wi = si.wi
            _, _, alpha = self._params(si)
            a2 = dr.square(alpha)
            ct2 = (1 - sample2.x) / dr.maximum(1 + (a2 - 1) * sample2.x, 1e-12)
            ct = dr.safe_sqrt(ct2)
            st = dr.safe_sqrt(1 - ct2)
            s, c = dr.sincos(2 * dr.pi * sample2.y)
            m = mi.Vector3f(st * c, st * s, ct)
            wo_s = 2 * dr.dot(wi, m) * m - wi
            wo_d = mi.warp.square_to_cosine_hemisphere(sample2)
            pick_s = sample1 < self.p_spec
            wo = dr.select(pick_s, wo_s, wo_d)
            bs = dr.zeros(mi.BSDFSample3f)
            bs.wo = wo
            bs.eta = 1.0
            bs.sampled_component = dr.select(pick_s, mi.UInt32(1), mi.UInt32(0))
            bs.sampled_type = dr.select(pick_s, mi.UInt32(+mi.BSDFFlags.GlossyReflection),
                                        mi.UInt32(+mi.BSDFFlags.DiffuseReflection))
            val, pdf_s, pdf_d = self._f_cos(si, wi, wo)
            bs.pdf = self._pdf_mix(pdf_s, pdf_d)
            ok = active & (mi.Frame3f.cos_theta(wi) > 0) & (mi.Frame3f.cos_theta(wo) > 0) \
                & (bs.pdf > 0)
            bs.pdf = dr.select(ok, bs.pdf, 0)
            return bs, dr.select(ok, val / dr.maximum(bs.pdf, 1e-20), 0)

        def eval(self, ctx, si, wo, active=True):
            val, _, _ = self._f_cos(si, si.wi, wo)
            return dr.select(active, val, 0)

        def pdf(self, ctx, si, wo, active=True):
            _, pdf_s, pdf_d = self._f_cos(si, si.wi, wo)
            return dr.select(active, self._pdf_mix(pdf_s, pdf_d), 0)

        def eval_pdf(self, ctx, si, wo, active=True):
            val, pdf_s, pdf_d = self._f_cos(si, si.wi, wo)
            return dr.select(active, val, 0), dr.select(active, self._pdf_mix(pdf_s, pdf_d), 0)

        def traverse(self, callback):
            callback.put('base', self.base, mi.ParamFlags.NonDifferentiable)

        def parameters_changed(self, keys):
            pass

        def to_string(self):
            return f'GltfBSDF[base={self.base}, metallic={self.metallic}, roughness={self.roughness}]'

    mi.register_bsdf('gltfpbr', lambda props: GltfBSDF(props))
    return mi, dr


def bsdf_dict(base, metallic, roughness):
    return {'type': 'twosided', 'bsdf': {
        'type': 'gltfpbr', 'base_r': float(base[0]), 'base_g': float(base[1]),
        'base_b': float(base[2]), 'metallic': float(metallic), 'roughness': float(roughness)}}


def numpy_f(base, metallic, roughness, v, l):
    """The specification's formula, independently in numpy (v, l unit, n = +Z)."""
    a2 = roughness ** 4
    h = (v + l) / np.linalg.norm(v + l)
    nl, nv, nh, vh = l[2], v[2], h[2], min(max(v @ h, 0.0), 1.0)
    d = a2 / (np.pi * (nh * nh * (a2 - 1) + 1) ** 2)
    vis = 0.5 / (nl * np.sqrt(nv * nv * (1 - a2) + a2) + nv * np.sqrt(nl * nl * (1 - a2) + a2))
    c5 = (1 - vh) ** 5
    base = np.asarray(base)
    fd = 0.04 + 0.96 * c5
    return (1 - metallic) * ((1 - fd) * base / np.pi + fd * d * vis) \
        + metallic * (base + (1 - base) * c5) * d * vis


def check():
    mi, dr = register()
    cases = [([0.9, 0.5, 0.3], 0.0, 0.3), ([0.9, 0.5, 0.3], 1.0, 0.55), ([0.2, 0.7, 0.4], 0.4, 1.0)]
    rng = np.random.default_rng(1)
    for base, metallic, roughness in cases:
        b = mi.load_dict({'type': 'gltfpbr', 'base_r': base[0], 'base_g': base[1],
                          'base_b': base[2], 'metallic': metallic, 'roughness': roughness})
        v = np.array([0.4, -0.1, 0.9]); v /= np.linalg.norm(v)
        si = dr.zeros(mi.SurfaceInteraction3f)
        si.wi = mi.Vector3f(*map(float, v))
        ctx = mi.BSDFContext()
        # eval against the numpy transcription
        for _ in range(20):
            l = rng.normal(size=3); l[2] = abs(l[2]); l /= np.linalg.norm(l)
            got = np.array(b.eval(ctx, si, mi.Vector3f(*map(float, l)))).ravel()
            want = numpy_f(base, metallic, roughness, v, l) * l[2]
            assert np.allclose(got, want, rtol=1e-5, atol=1e-7), (got, want)
        # the albedo by quadrature against the sample weights' mean
        nt, npp = 512, 256
        t = (np.arange(nt) + 0.5) / nt * np.pi / 2
        p = (np.arange(npp) + 0.5) / npp * 2 * np.pi
        albedo = np.zeros(3)
        for ti in t:
            for pj in p[::1]:
                l = np.array([np.sin(ti) * np.cos(pj), np.sin(ti) * np.sin(pj), np.cos(ti)])
                albedo += numpy_f(base, metallic, roughness, v, l) * l[2] * np.sin(ti)
        albedo *= (np.pi / 2 / nt) * (2 * np.pi / npp)
        n = 1 << 18
        si_n = dr.zeros(mi.SurfaceInteraction3f, n)
        si_n.wi = mi.Vector3f(*map(float, v))
        s1 = mi.Float(rng.random(n))
        s2 = mi.Point2f(rng.random(n), rng.random(n))
        _, w = b.sample(ctx, si_n, s1, s2)
        w = np.array(w).reshape(3, -1) if np.array(w).shape[0] == 3 else np.array(w).T
        mean, se = w.mean(axis=1), w.std(axis=1) / np.sqrt(n)
        assert np.all(np.abs(mean - albedo) < 4 * se + 1e-4), (mean, se, albedo)
        print(f'gltfpbr base {base} metallic {metallic} roughness {roughness}: eval matches; '
              f'albedo {albedo.round(4)} sampled {mean.round(4)} +- {se.round(4)}')


def build(case, base_dir, spp):
    mi, _ = register()
    scene = {'type': 'scene',
             'integrator': {'type': 'aov', 'aovs': 'nn:sh_normal',
                            'img': {'type': 'path', 'max_depth': int(case.get('max_depth', 16)),
                                    'hide_emitters': False}},
             'emitter': {'type': 'envmap', 'filename': os.path.join(base_dir, case['env']),
                         'scale': 1.0, 'to_world': mi.ScalarTransform4f().rotate(
                             [0, 1, 0], float(case.get('env_rotation_deg', 0)))}}
    cam = case['camera']
    scene['sensor'] = ref.camera_dict(cam['type'], cam['origin'], cam['target'], cam['up'],
                                      fov=cam.get('fov_deg', 40.0),
                                      ortho_half_width=cam.get('half_width', 1.0),
                                      width=case['width'], height=case['height'], spp=spp)
    if case['name'] == 'gltf-textured':
        bsdf = bsdf_dict([1.0, 1.0, 1.0], 1.0, 1.0)
        tex = lambda f, raw: {'type': 'bitmap', 'filename': os.path.join(base_dir, f),
                              'filter_type': 'nearest', 'raw': raw, 'wrap_mode': 'repeat'}
        bsdf['bsdf']['base_color_texture'] = tex('textured_base.png', False)
        bsdf['bsdf']['metallic_roughness_texture'] = tex('textured_mr.png', True)
        scene['sphere'] = {'type': 'obj', 'filename': os.path.join(base_dir, 'textured_sphere.obj'),
                           'face_normals': False, 'bsdf': bsdf}
        return mi.load_dict(scene)
    if case['name'] != 'gltf-spheres':
        raise SystemExit(f"render_reference: no Mitsuba scene for case {case['name']!r}")
    # make_assets.py's grid: the sphere mesh at (2.5 (c - 2), 2.5 (2 - r), 0).
    for r in range(5):
        for c in range(5):
            scene[f's{r}{c}'] = {
                'type': 'obj', 'filename': os.path.join(base_dir, 'sphere.obj'),
                'face_normals': False,
                'to_world': mi.ScalarTransform4f().translate([2.5 * (c - 2), 2.5 * (2 - r), 0.0]),
                'bsdf': bsdf_dict([0.9, 0.5, 0.3], r / 4.0, 0.1 + 0.9 * c / 4.0)}
    return mi.load_dict(scene)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('case', nargs='?')
    ap.add_argument('--check', action='store_true')
    ap.add_argument('--spp', type=int, default=1024)
    ap.add_argument('-o', '--out')
    a = ap.parse_args()
    if a.check:
        check()
        return
    cases = {c['name']: c for c in json.load(open(os.path.join(HERE, 'cases.json')))['cases']}
    case = cases[a.case]
    res = ref.render(build(case, HERE, a.spp), a.spp, passes=max(2, a.spp // 64), seed=0)
    ref.write_exr_zip(a.out, res)
    print(f"{a.case}: {a.spp} spp in {res['seconds']:.1f} s -> {a.out}")


if __name__ == '__main__':
    main()
