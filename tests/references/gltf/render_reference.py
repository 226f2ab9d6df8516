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
sphere.obj beside it by make_assets.py, placed 25 times with the file's materials),
`gltf-textured` and `gltf-flight-helmet`.
Uses ../../../../shared/tools/mitsuba/reference.py for the variant, the camera, the
render passes and the EXR (R, G, B, SE.*, N.*).

    mitsuba-venv/bin/python tests/references/gltf/render_reference.py --check
    mitsuba-venv/bin/python tests/references/gltf/render_reference.py gltf-spheres --spp 1024 -o tests/references/gltf/spheres.exr
    mitsuba-venv/bin/python tests/references/gltf/render_reference.py gltf-flight-helmet --spp 2048 -o tests/references/gltf/flight_helmet.exr

`gltf-flight-helmet` reads ../shared/data/gltf/FlightHelmet/FlightHelmet.gltf itself
(`gltf_shapes`): normal maps in the glTF tangent frame with glint's rules for shading
normals (`glint_sides`), BLEND coverage and single-sided materials' culled back faces as
null interactions (`gltfcover`), rendered with `volpath` (docs/validation.md).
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
            # Optional normal map (raw) with its scale, read in the glTF tangent frame of
            # the mesh's `vertex_tangent` (xyz) and `vertex_tsign` (w) attributes.
            self.normal_tex = props.get('normal_texture', None)
            self.normal_scale = float(props.get('normal_scale', 1.0))
            # glint's path tracer's rules for shading normals (glint-trace
            # integrator.rs): both directions above the (mapped) shading normal and on
            # the same side of the geometric normal; `double_sided` flips the mapped
            # normal towards the viewer. Off: the shading frame's z alone (the rules of
            # the spheres' references, wrapped in `twosided`).
            self.glint_sides = bool(props.get('glint_sides', False))
            self.double_sided = bool(props.get('double_sided', False))
            self.p_spec = float(props.get('p_spec', 0.5))
            sides = mi.BSDFFlags.FrontSide | mi.BSDFFlags.BackSide if self.double_sided \
                else mi.BSDFFlags.FrontSide
            self.m_flags = mi.BSDFFlags.DiffuseReflection | mi.BSDFFlags.GlossyReflection | sides
            self.m_components = [mi.BSDFFlags.DiffuseReflection | sides,
                                 mi.BSDFFlags.GlossyReflection | sides]

        def _normals(self, si):
            """(n, ng): the shading normal (the normal map's, where there is one) and the
            geometric normal, in si's shading frame; n flipped towards wi where the
            material is double-sided."""
            n = mi.Vector3f(0, 0, 1)
            if self.normal_tex is not None:
                t = si.sh_frame.to_local(si.shape.eval_attribute_3('vertex_tangent', si))
                w = si.shape.eval_attribute_1('vertex_tsign', si)
                t = t - n * t.z
                tl = dr.norm(t)
                t = t / dr.maximum(tl, 1e-20)
                b = dr.select(w < 0, -1.0, 1.0) * dr.cross(n, t)
                c = self.normal_tex.eval(si)
                ts = mi.Vector3f((2 * c[0] - 1) * self.normal_scale,
                                 (2 * c[1] - 1) * self.normal_scale, 2 * c[2] - 1)
                mapped = dr.normalize(t * ts.x + b * ts.y + n * ts.z)
                n = dr.select(tl > 0, mapped, n)
            ng = si.to_local(si.n)
            if self.double_sided:
                n = dr.select(dr.dot(n, si.wi) < 0, -n, n)
            return n, ng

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
            n, ng = self._normals(si) if self.glint_sides else (mi.Vector3f(0, 0, 1), None)
            ci, co = dr.dot(n, wi), dr.dot(n, wo)
            h = dr.normalize(wi + wo)
            ch, vh = dr.dot(n, h), dr.clip(dr.dot(wi, h), 0, 1)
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
            if ng is not None:
                ok &= dr.dot(wi, ng) * dr.dot(wo, ng) > 0
            pdf_s = d * ch / (4 * dr.maximum(dr.abs_dot(wo, h), 1e-12))
            return dr.select(ok, f * co, 0), dr.select(ok, pdf_s, 0), \
                dr.select(ok, co * dr.inv_pi, 0)

        def _pdf_mix(self, pdf_s, pdf_d):
            return self.p_spec * pdf_s + (1 - self.p_spec) * pdf_d

        def sample(self, ctx, si, sample1, sample2, active=True):
            n, _ = self._normals(si) if self.glint_sides else (mi.Vector3f(0, 0, 1), None)
            frame = mi.Frame3f(n)
            wi = frame.to_local(si.wi)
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
            wo = frame.to_world(dr.select(pick_s, wo_s, wo_d))
            bs = dr.zeros(mi.BSDFSample3f)
            bs.wo = wo
            bs.eta = 1.0
            bs.sampled_component = dr.select(pick_s, mi.UInt32(1), mi.UInt32(0))
            bs.sampled_type = dr.select(pick_s, mi.UInt32(+mi.BSDFFlags.GlossyReflection),
                                        mi.UInt32(+mi.BSDFFlags.DiffuseReflection))
            val, pdf_s, pdf_d = self._f_cos(si, si.wi, wo)
            bs.pdf = self._pdf_mix(pdf_s, pdf_d)
            ok = active & (dr.dot(n, si.wi) > 0) & (dr.dot(n, wo) > 0) & (bs.pdf > 0)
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

    class CoverBSDF(mi.BSDF):
        """glTF coverage around a nested BSDF, as glint's path tracer has it
        (glint-trace scene.rs `coverage_along`): the surface passes the light (a null
        interaction) with probability 1 - c, c the base colour's alpha (`opacity`; 1
        without) on front faces and 0 on the back faces (against the winding's normal)
        of `single_sided` materials — glTF's back-face culling, for every ray. Mitsuba's
        `mask` without the culling; `volpath` applies `eval_null_transmission` to its
        shadow rays."""

        def __init__(self, props):
            mi.BSDF.__init__(self, props)
            self.nested = props['bsdf']
            self.opacity = props.get('opacity', None)
            self.single_sided = bool(props.get('single_sided', False))
            null = mi.BSDFFlags.Null | mi.BSDFFlags.FrontSide | mi.BSDFFlags.BackSide
            self.m_components = [self.nested.flags(i) for i in range(self.nested.component_count())] + [null]
            self.m_flags = self.nested.flags() | null

        def _cover(self, si):
            c = mi.Float(1.0)
            if self.opacity is not None:
                c = dr.clip(self.opacity.eval_1(si), 0, 1)
            if self.single_sided:
                back = dr.dot(si.wi, si.to_local(si.n)) < 0
                c = dr.select(back, 0.0, c)
            return c

        def sample(self, ctx, si, sample1, sample2, active=True):
            c = self._cover(si)
            pick = sample1 < c
            bs, w = self.nested.sample(ctx, si, sample1 / dr.maximum(c, 1e-20), sample2, active & pick)
            null = dr.zeros(mi.BSDFSample3f)
            null.wo = -si.wi
            null.pdf = 1 - c
            null.eta = 1.0
            null.sampled_component = mi.UInt32(len(self.m_components) - 1)
            null.sampled_type = mi.UInt32(+mi.BSDFFlags.Null)
            bs.pdf = bs.pdf * c
            out = dr.select(pick, bs, null)
            return out, dr.select(active, dr.select(pick, w, 1.0), 0)

        def eval(self, ctx, si, wo, active=True):
            return self.nested.eval(ctx, si, wo, active) * self._cover(si)

        def pdf(self, ctx, si, wo, active=True):
            return self.nested.pdf(ctx, si, wo, active) * self._cover(si)

        def eval_pdf(self, ctx, si, wo, active=True):
            v, p = self.nested.eval_pdf(ctx, si, wo, active)
            c = self._cover(si)
            return v * c, p * c

        def eval_null_transmission(self, si, active=True):
            return mi.Color3f(1 - self._cover(si))

        def traverse(self, callback):
            pass

        def parameters_changed(self, keys):
            pass

        def to_string(self):
            return f'CoverBSDF[single_sided={self.single_sided}]'

    mi.register_bsdf('gltfcover', lambda props: CoverBSDF(props))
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


def gltf_accessor(doc, blob, index):
    """Accessor `index` of a glTF document with binary buffer `blob` as a numpy array
    (count × components), any byteStride."""
    a = doc['accessors'][index]
    view = doc['bufferViews'][a['bufferView']]
    dtype = {5126: np.float32, 5125: np.uint32, 5123: np.uint16, 5121: np.uint8}[a['componentType']]
    comps = {'SCALAR': 1, 'VEC2': 2, 'VEC3': 3, 'VEC4': 4}[a['type']]
    item = np.dtype(dtype).itemsize * comps
    stride = view.get('byteStride', item)
    start = view.get('byteOffset', 0) + a.get('byteOffset', 0)
    raw = np.frombuffer(blob, np.uint8, count=stride * (a['count'] - 1) + item, offset=start)
    rows = np.lib.stride_tricks.as_strided(raw, (a['count'], item), (stride, 1))
    return np.ascontiguousarray(rows).view(dtype).reshape(a['count'], comps)


def gltf_shapes(mi, path):
    """The meshes of a glTF file without node transforms (the Flight Helmet's nodes have
    none; checked) as Mitsuba meshes with their materials as `gltfpbr` with glint's
    rules for shading normals: textures as bitmaps (base colour sRGB-decoded, the
    others raw; bilinear, repeat, the top level as glint's path tracer reads them), the
    glTF coordinates as they are (Mitsuba's bitmaps, like glTF, put v = 0 at the top
    row), TANGENT as the `vertex_tangent` and `vertex_tsign` attributes, and BLEND or
    BLEND coverage and single-sided materials' culled back faces through `gltfcover`
    (stochastic transparency, which `volpath` also applies to shadow rays)."""
    doc = json.load(open(path))
    folder = os.path.dirname(path)
    blob = open(os.path.join(folder, doc['buffers'][0]['uri']), 'rb').read()
    for node in doc['nodes']:
        if any(k in node for k in ('matrix', 'translation', 'rotation', 'scale', 'children')):
            raise SystemExit(f'{path}: node transforms are not exported here')
    textures = {}

    def bitmap(slot, raw, channel=None):
        image = doc['images'][doc['textures'][slot['index']]['source']]
        f = os.path.join(folder, image['uri'])
        key = (f, raw, channel)
        if key not in textures:
            if channel is None:
                textures[key] = mi.load_dict({'type': 'bitmap', 'filename': f, 'raw': raw,
                                              'filter_type': 'bilinear', 'wrap_mode': 'repeat'})
            else:
                # One channel as its own raw bitmap (the base colour's alpha).
                b = np.array(mi.Bitmap(f))[..., channel].astype(np.float32) / 255.0
                textures[key] = mi.load_dict({'type': 'bitmap', 'bitmap': mi.Bitmap(b[..., None]),
                                              'raw': True, 'filter_type': 'bilinear',
                                              'wrap_mode': 'repeat'})
        return textures[key]

    shapes = {}
    for mi_index, mesh in enumerate(doc['meshes']):
        for pi, prim in enumerate(mesh['primitives']):
            attr = prim['attributes']
            pos = gltf_accessor(doc, blob, attr['POSITION']).astype(np.float32)
            nrm = gltf_accessor(doc, blob, attr['NORMAL']).astype(np.float32)
            uv = gltf_accessor(doc, blob, attr['TEXCOORD_0']).astype(np.float32)
            tan = gltf_accessor(doc, blob, attr['TANGENT']).astype(np.float32)
            idx = gltf_accessor(doc, blob, prim['indices']).astype(np.uint32).reshape(-1)
            m = doc['materials'][prim['material']]
            pbr = m.get('pbrMetallicRoughness', {})
            factor = pbr.get('baseColorFactor', [1.0, 1.0, 1.0, 1.0])
            bsdf = {'type': 'gltfpbr', 'base_r': factor[0], 'base_g': factor[1],
                    'base_b': factor[2], 'metallic': pbr.get('metallicFactor', 1.0),
                    'roughness': pbr.get('roughnessFactor', 1.0), 'glint_sides': True,
                    'double_sided': bool(m.get('doubleSided', False))}
            if 'baseColorTexture' in pbr:
                bsdf['base_color_texture'] = bitmap(pbr['baseColorTexture'], False)
            if 'metallicRoughnessTexture' in pbr:
                bsdf['metallic_roughness_texture'] = bitmap(pbr['metallicRoughnessTexture'], True)
            if 'normalTexture' in m:
                bsdf['normal_texture'] = bitmap(m['normalTexture'], True)
                bsdf['normal_scale'] = m['normalTexture'].get('scale', 1.0)
            bsdf = mi.load_dict(bsdf)
            mode = m.get('alphaMode', 'OPAQUE')
            cover = {'type': 'gltfcover', 'bsdf': bsdf,
                     'single_sided': not m.get('doubleSided', False)}
            if mode != 'OPAQUE':
                if mode == 'MASK' or factor[3] != 1.0 or 'baseColorTexture' not in pbr:
                    raise SystemExit(f'{path}: only BLEND by the base colour alpha is exported')
                cover['opacity'] = bitmap(pbr['baseColorTexture'], True, 3)
            if mode != 'OPAQUE' or cover['single_sided']:
                bsdf = mi.load_dict(cover)
            props = mi.Properties()
            props['bsdf'] = bsdf
            shape = mi.Mesh(f"{mesh.get('name', mi_index)}_{pi}", len(pos), len(idx) // 3, props,
                            has_vertex_normals=True, has_vertex_texcoords=True)
            params = mi.traverse(shape)
            params['vertex_positions'] = mi.Float(pos.ravel())
            params['vertex_normals'] = mi.Float(nrm.ravel())
            params['vertex_texcoords'] = mi.Float(uv.ravel())
            params['faces'] = mi.UInt32(idx)
            params.update()
            shape.add_attribute('vertex_tangent', 3, mi.Float(tan[:, :3].ravel()))
            shape.add_attribute('vertex_tsign', 1, mi.Float(tan[:, 3].copy()))
            shapes[f'gltf_{mi_index}_{pi}'] = shape
    return shapes


def check_normal_map():
    """gltfpbr's normal mapping at a real intersection (one triangle in z = 0 facing +z,
    TANGENT +x with w = +1, a constant normal-map texel) against numpy_f in the mapped
    frame n' = normalize(T ts.x + B ts.y + N ts.z), B = w N x T, with glint's rules
    (both directions above n' and above the geometric normal), eval and sampling."""
    mi, dr = register()
    code = np.array([0.75, 0.35, 0.9], np.float32)
    scale = 0.8
    ts = np.array([(2 * code[0] - 1) * scale, (2 * code[1] - 1) * scale, 2 * code[2] - 1])
    n_map = ts / np.linalg.norm(ts)  # T = +x, B = +y, N = +z
    base, metallic, roughness = [0.9, 0.5, 0.3], 0.3, 0.45
    bsdf = mi.load_dict({
        'type': 'gltfpbr', 'base_r': base[0], 'base_g': base[1], 'base_b': base[2],
        'metallic': metallic, 'roughness': roughness, 'glint_sides': True,
        'normal_scale': scale,
        'normal_texture': {'type': 'bitmap', 'bitmap': mi.Bitmap(code.reshape(1, 1, 3)),
                           'raw': True, 'filter_type': 'nearest'}})
    props = mi.Properties()
    props['bsdf'] = bsdf
    mesh = mi.Mesh('tri', 3, 1, props, has_vertex_normals=True, has_vertex_texcoords=True)
    params = mi.traverse(mesh)
    params['vertex_positions'] = mi.Float(np.array([-5, -5, 0, 5, -5, 0, 0, 5, 0], np.float32))
    params['vertex_normals'] = mi.Float(np.array([0, 0, 1] * 3, np.float32))
    params['vertex_texcoords'] = mi.Float(np.array([0, 0, 1, 0, 0, 1], np.float32))
    params['faces'] = mi.UInt32([0, 1, 2])
    params.update()
    mesh.add_attribute('vertex_tangent', 3, mi.Float(np.array([1, 0, 0] * 3, np.float32)))
    mesh.add_attribute('vertex_tsign', 1, mi.Float(np.ones(3, np.float32)))
    scene = mi.load_dict({'type': 'scene', 'tri': mesh})
    v = np.array([-0.3, 0.5, 0.8]); v /= np.linalg.norm(v)
    si = scene.ray_intersect(mi.Ray3f(mi.Point3f(*map(float, v)), mi.Vector3f(*map(float, -v))))
    assert bool(si.is_valid()[0])
    ctx = mi.BSDFContext()
    # numpy in the mapped frame
    t = np.cross([0.0, 1.0, 0.0], n_map); t /= np.linalg.norm(t)
    b = np.cross(n_map, t)
    to_map = np.stack([t, b, n_map])

    def want(l):
        if l @ n_map <= 0 or v @ n_map <= 0 or l[2] * v[2] <= 0:
            return np.zeros(3)
        return numpy_f(base, metallic, roughness, to_map @ v, to_map @ l) * (l @ n_map)
    rng = np.random.default_rng(2)
    for _ in range(40):
        l = rng.normal(size=3); l /= np.linalg.norm(l)
        wo = si.to_local(mi.Vector3f(*map(float, l)))
        got = np.array(bsdf.eval(ctx, si, wo)).ravel()
        assert np.allclose(got, want(l), rtol=1e-4, atol=1e-6), (l, got, want(l))
    # the albedo over world directions by quadrature against the sample weights' mean
    nt, npp = 512, 512
    albedo = np.zeros(3)
    for ti in (np.arange(nt) + 0.5) / nt * np.pi / 2:
        for pj in (np.arange(npp) + 0.5) / npp * 2 * np.pi:
            l = np.array([np.sin(ti) * np.cos(pj), np.sin(ti) * np.sin(pj), np.cos(ti)])
            albedo += want(l) * np.sin(ti)
    albedo *= (np.pi / 2 / nt) * (2 * np.pi / npp)
    n = 1 << 16
    si_n = dr.gather(type(si), si, mi.UInt32(np.zeros(n, np.uint32)))
    _, w = bsdf.sample(ctx, si_n, mi.Float(rng.random(n)),
                       mi.Point2f(rng.random(n), rng.random(n)))
    w = np.array(w).reshape(3, -1) if np.array(w).shape[0] == 3 else np.array(w).T
    mean, se = w.mean(axis=1), w.std(axis=1) / np.sqrt(n)
    assert np.all(np.abs(mean - albedo) < 4 * se + 2e-3), (mean, se, albedo)
    print(f'gltfpbr normal-mapped (n\' = {n_map.round(3)}): eval matches; albedo '
          f'{albedo.round(4)} sampled {mean.round(4)} +- {se.round(4)}')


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
    if case['name'] == 'gltf-flight-helmet':
        # Mitsuba's volpath: its shadow rays pass null (gltfcover) surfaces with their
        # transmission, as glint's path tracer's do; path treats them as opaque.
        scene['integrator']['img']['type'] = 'volpath'
        scene.update(gltf_shapes(mi, os.path.join(base_dir, case['object']['path'])))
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
        check_normal_map()
        return
    cases = {c['name']: c for c in json.load(open(os.path.join(HERE, 'cases.json')))['cases']}
    case = cases[a.case]
    res = ref.render(build(case, HERE, a.spp), a.spp, passes=max(2, a.spp // 64), seed=0)
    ref.write_exr_zip(a.out, res)
    print(f"{a.case}: {a.spp} spp in {res['seconds']:.1f} s -> {a.out}")


if __name__ == '__main__':
    main()
