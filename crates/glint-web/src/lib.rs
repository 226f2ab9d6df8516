//! glint-web: glint in the browser. The real-time renderer (glint-gpu, WGSL) on WebGPU
//! drawing into a canvas, with the viewer's panel and orbit camera, and the baker for every
//! engine target downloaded as one .zip — a static page (crates/glint-web/www) over this
//! crate's .wasm, built and served by `bash scripts/web.sh` (docs/web.md).
//!
//! Modules: [`options`] (the panel as plain data, checked at the edge), [`session`] (the
//! page's work through the library entry points `glint render`, `bake` and `sh` call: the
//! same bytes as the CLI), [`zip`] (a deterministic stored .zip). The browser bindings
//! (wasm-bindgen, the canvas surface and the frame loop's state) exist on wasm32 only; the
//! rest builds and is tested natively too.

#![warn(missing_docs)]

pub mod options;
pub mod session;
pub mod zip;

#[cfg(target_arch = "wasm32")]
mod bindings;
