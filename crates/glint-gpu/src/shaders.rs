//! The WGSL sources, assembled into shader modules (WGSL has no includes): every module
//! starts with `shaders/common.wgsl`; the real-time shading module puts the generated
//! constants ([`crate::uniforms::wgsl_constants`]) before it and the routines of
//! `shaders/render/`, one file each, after it, in [`RENDER_PARTS`]' order.

use crate::uniforms::wgsl_constants;

/// The real-time shading module's files (`shaders/render/`), in the order they are joined.
pub const RENDER_PARTS: [(&str, &str); 15] = [
    ("scene", include_str!("shaders/render/scene.wgsl")),
    (
        "environment",
        include_str!("shaders/render/environment.wgsl"),
    ),
    ("brdf", include_str!("shaders/render/brdf.wgsl")),
    ("glass", include_str!("shaders/render/glass.wgsl")),
    ("ltc", include_str!("shaders/render/ltc.wgsl")),
    (
        "distant_lights",
        include_str!("shaders/render/distant_lights.wgsl"),
    ),
    ("occlusion", include_str!("shaders/render/occlusion.wgsl")),
    ("self_rays", include_str!("shaders/render/self_rays.wgsl")),
    ("scene_rays", include_str!("shaders/render/scene_rays.wgsl")),
    ("surface", include_str!("shaders/render/surface.wgsl")),
    ("sky", include_str!("shaders/render/sky.wgsl")),
    ("mesh", include_str!("shaders/render/mesh.wgsl")),
    ("gltf", include_str!("shaders/render/gltf.wgsl")),
    ("shadow", include_str!("shaders/render/shadow.wgsl")),
    ("sphere", include_str!("shaders/render/sphere.wgsl")),
];

/// The shared prelude, after the generated constants.
const COMMON: &str = include_str!("shaders/common.wgsl");

/// The real-time shading module (the HDR pass and the shadow passes).
pub fn render_source() -> String {
    let mut src = wgsl_constants();
    src.push_str(COMMON);
    for (_, part) in RENDER_PARTS {
        src.push('\n');
        src.push_str(part);
    }
    src
}

/// The output pass (supersampled pixels averaged, exposure, tone mapping).
pub fn post_source() -> String {
    format!("{COMMON}{}", include_str!("shaders/post.wgsl"))
}

/// The compute passes of the GPU bake.
pub fn bake_source() -> String {
    format!("{COMMON}{}", include_str!("shaders/bake.wgsl"))
}
