//! Environment maps: layouts, texel ↔ direction mapping, exact texel solid angles,
//! bilinear lookup and conversion between layouts.
//!
//! An [`EnvMap`] holds either one image (lat-long, angular probe) or six cube faces (the
//! two crosses and face sets are split into faces on load). Every texel has a direction
//! and an exact solid angle ([`EnvMap::row_geometry`]); the solid angles of any map sum to
//! 4π. Conventions: docs/conventions.md.

pub mod cube;
pub mod latlong;
pub mod probe;

pub use latlong::LatLongRows;

use crate::decode::{self, Decoded};
use crate::{Error, Result, RgbImage};
use std::path::{Path, PathBuf};

/// The world frame every direction is in (docs/conventions.md), as bundles and SH files name it.
pub const FRAME: &str = "right-handed, +Y up";

/// How an environment is laid out in its file(s).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// Equirectangular, 2:1.
    LatLong,
    /// Debevec angular light probe, 1:1.
    AngularProbe,
    /// Horizontal cross of cube faces, 4:3.
    CrossHorizontal,
    /// Vertical cross of cube faces, 3:4 (−Z cell turned 180°).
    CrossVertical,
    /// Six face files px, nx, py, ny, pz, nz.
    Faces,
}

impl Layout {
    /// All layouts, in a fixed order.
    pub const ALL: [Layout; 5] = [
        Layout::LatLong,
        Layout::AngularProbe,
        Layout::CrossHorizontal,
        Layout::CrossVertical,
        Layout::Faces,
    ];

    /// The name used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Layout::LatLong => "latlong",
            Layout::AngularProbe => "probe",
            Layout::CrossHorizontal => "cross-horizontal",
            Layout::CrossVertical => "cross-vertical",
            Layout::Faces => "faces",
        }
    }

    /// Parses a layout name (also accepts a few common synonyms).
    pub fn parse(s: &str) -> Option<Layout> {
        match s {
            "latlong" | "equirect" | "equirectangular" => Some(Layout::LatLong),
            "probe" | "angular" | "angular-probe" => Some(Layout::AngularProbe),
            "cross-horizontal" | "hcross" => Some(Layout::CrossHorizontal),
            "cross-vertical" | "vcross" => Some(Layout::CrossVertical),
            "faces" | "cube" => Some(Layout::Faces),
            _ => None,
        }
    }

    /// The layout a `w`×`h` image's aspect ratio implies.
    pub fn detect(w: usize, h: usize) -> Option<Layout> {
        if w == 2 * h {
            Some(Layout::LatLong)
        } else if w == h {
            Some(Layout::AngularProbe)
        } else if 4 * w == 3 * h && w % 3 == 0 {
            Some(Layout::CrossVertical)
        } else if 3 * w == 4 * h && w % 4 == 0 {
            Some(Layout::CrossHorizontal)
        } else {
            None
        }
    }
}

#[derive(Clone, Debug)]
enum Storage {
    /// Lat-long or probe.
    Single(RgbImage),
    /// Faces px, nx, py, ny, pz, nz, each square of one size.
    Cube(Vec<RgbImage>),
}

/// An environment map in one of the [`Layout`]s.
#[derive(Clone, Debug)]
pub struct EnvMap {
    layout: Layout,
    rows: LatLongRows,
    storage: Storage,
}

/// Options for [`EnvMap::load`].
#[derive(Clone, Copy, Debug, Default)]
pub struct LoadOptions {
    /// Force a layout instead of detecting it from the aspect ratio.
    pub layout: Option<Layout>,
    /// Row placement of lat-long maps.
    pub rows: LatLongRows,
}

/// A loaded map, how many texels were invalid, and its source size.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The map.
    pub env: EnvMap,
    /// Texels that were NaN, infinite or negative (set to zero).
    pub invalid_texels: usize,
    /// Width of the file (of one face for face sets), texels.
    pub width: usize,
    /// Height of the file (of one face for face sets), texels.
    pub height: usize,
}

impl EnvMap {
    /// A lat-long map (any aspect ratio; 2:1 is the norm).
    pub fn latlong(image: RgbImage, rows: LatLongRows) -> Self {
        EnvMap {
            layout: Layout::LatLong,
            rows,
            storage: Storage::Single(image),
        }
    }

    /// An angular probe; the image must be square.
    pub fn probe(image: RgbImage) -> Result<Self> {
        if image.width != image.height {
            return Err(Error::Invalid(format!(
                "angular probe must be square, got {}x{}",
                image.width, image.height
            )));
        }
        Ok(EnvMap {
            layout: Layout::AngularProbe,
            rows: LatLongRows::Centre,
            storage: Storage::Single(image),
        })
    }

    /// A cube from six square faces of one size, in order px, nx, py, ny, pz, nz.
    pub fn cube(faces: Vec<RgbImage>, layout: Layout) -> Result<Self> {
        if faces.len() != 6 {
            return Err(Error::Invalid(format!(
                "a cube needs 6 faces, got {}",
                faces.len()
            )));
        }
        let s = faces[0].width;
        for (f, img) in faces.iter().enumerate() {
            if img.width != img.height || img.width != s || s == 0 {
                return Err(Error::Invalid(format!(
                    "face {} is {}x{}, expected {s}x{s}",
                    cube::FACE_NAMES[f],
                    img.width,
                    img.height
                )));
            }
        }
        Ok(EnvMap {
            layout,
            rows: LatLongRows::Centre,
            storage: Storage::Cube(faces),
        })
    }

    /// Splits a cross image into faces.
    pub fn from_cross(image: &RgbImage, layout: Layout) -> Result<Self> {
        let (cells, cols, rws) = match layout {
            Layout::CrossHorizontal => (cube::CROSS_HORIZONTAL_CELLS, 4, 3),
            Layout::CrossVertical => (cube::CROSS_VERTICAL_CELLS, 3, 4),
            _ => return Err(Error::Invalid("not a cross layout".into())),
        };
        if image.width % cols != 0
            || image.height % rws != 0
            || image.width / cols != image.height / rws
        {
            return Err(Error::Invalid(format!(
                "{} needs {cols}x{rws} square cells, image is {}x{}",
                layout.name(),
                image.width,
                image.height
            )));
        }
        let s = image.width / cols;
        let faces = cells
            .iter()
            .enumerate()
            .map(|(f, &(cx, cy))| {
                let face = image.crop(cx * s, cy * s, s, s);
                if layout == Layout::CrossVertical && f == 5 {
                    face.rotated_180()
                } else {
                    face
                }
            })
            .collect();
        EnvMap::cube(faces, layout)
    }

    /// Interprets a decoded image with `layout` (detected from the aspect ratio if None).
    pub fn from_image(
        path: &Path,
        image: RgbImage,
        layout: Option<Layout>,
        rows: LatLongRows,
    ) -> Result<Self> {
        let (w, h) = (image.width, image.height);
        let layout = match layout {
            Some(l) => l,
            None => Layout::detect(w, h).ok_or_else(|| {
                Error::layout(
                    path,
                    format!(
                        "aspect ratio {w}x{h} fits no layout (lat-long 2:1, angular probe 1:1, \
                         vertical cross 3:4, horizontal cross 4:3); use --layout"
                    ),
                )
            })?,
        };
        let wrap = |e: Error| match e {
            Error::Invalid(msg) => Error::layout(path, msg),
            e => e,
        };
        match layout {
            Layout::LatLong => Ok(EnvMap::latlong(image, rows)),
            Layout::AngularProbe => EnvMap::probe(image).map_err(wrap),
            Layout::CrossHorizontal | Layout::CrossVertical => {
                EnvMap::from_cross(&image, layout).map_err(wrap)
            }
            Layout::Faces => Err(Error::layout(
                path,
                "layout 'faces' needs a directory or a path containing {face}, not one image",
            )),
        }
    }

    /// Loads a map: one image file, a directory holding px/nx/py/ny/pz/nz, or a path
    /// containing `{face}`.
    pub fn load(path: &Path, opts: LoadOptions) -> Result<Loaded> {
        let is_faces = path.is_dir() || path.to_string_lossy().contains("{face}");
        if is_faces || opts.layout == Some(Layout::Faces) {
            return load_faces(path);
        }
        let Decoded {
            image,
            invalid_texels,
        } = decode::load(path)?;
        let (width, height) = (image.width, image.height);
        let env = EnvMap::from_image(path, image, opts.layout, opts.rows)?;
        Ok(Loaded {
            env,
            invalid_texels,
            width,
            height,
        })
    }

    /// The layout this map was given in.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// Lat-long row placement (meaningful for lat-long maps only).
    pub fn rows(&self) -> LatLongRows {
        self.rows
    }

    /// The images: one for lat-long and probe, six faces for cube layouts.
    pub fn images(&self) -> &[RgbImage] {
        match &self.storage {
            Storage::Single(img) => std::slice::from_ref(img),
            Storage::Cube(f) => f,
        }
    }

    /// Mutable images (same order as [`EnvMap::images`]).
    pub fn images_mut(&mut self) -> &mut [RgbImage] {
        match &mut self.storage {
            Storage::Single(img) => std::slice::from_mut(img),
            Storage::Cube(f) => f,
        }
    }

    /// True for the layouts stored as six faces.
    pub fn is_cube(&self) -> bool {
        matches!(self.storage, Storage::Cube(_))
    }

    /// Total texel count over all images.
    pub fn texel_count(&self) -> usize {
        self.images().iter().map(|i| i.pixels.len()).sum()
    }

    /// Direction and exact solid angle of every texel of row `y` of image `image`.
    /// Texels that carry no direction (outside the probe's disc) get solid angle 0.
    pub fn row_geometry(&self, image: usize, y: usize, dirs: &mut [[f64; 3]], omegas: &mut [f64]) {
        let img = &self.images()[image];
        let w = img.width;
        debug_assert!(dirs.len() == w && omegas.len() == w);
        match self.layout {
            Layout::LatLong => {
                let theta = latlong::row_theta(self.rows, img.height, y as f64);
                let omega = latlong::texel_solid_angle(self.rows, w, img.height, y);
                for x in 0..w {
                    dirs[x] = latlong::direction(theta, latlong::column_phi(w, x as f64));
                    omegas[x] = omega;
                }
            }
            Layout::AngularProbe => {
                for x in 0..w {
                    let (o, d) = probe::texel_geometry(w, x, y);
                    dirs[x] = d;
                    omegas[x] = o;
                }
            }
            _ => {
                for x in 0..w {
                    dirs[x] = cube::direction(image, w, x as f64 + 0.5, y as f64 + 0.5);
                    omegas[x] = cube::texel_solid_angle(w, x, y);
                }
            }
        }
    }

    /// Solid angle of the texel that direction `d` falls in, sr.
    pub fn texel_solid_angle_at(&self, d: [f64; 3]) -> f64 {
        let (k, x, y) = self.nearest_texel(d);
        let img = &self.images()[k];
        match self.layout {
            Layout::LatLong => latlong::texel_solid_angle(self.rows, img.width, img.height, y),
            Layout::AngularProbe => probe::texel_geometry(img.width, x, y).0,
            _ => cube::texel_solid_angle(img.width, x, y),
        }
    }

    /// Sum of all texel solid angles (4π up to rounding).
    pub fn total_solid_angle(&self) -> f64 {
        let mut total = 0.0;
        for (k, img) in self.images().iter().enumerate() {
            let mut d = vec![[0.0; 3]; img.width];
            let mut o = vec![0.0; img.width];
            for y in 0..img.height {
                self.row_geometry(k, y, &mut d, &mut o);
                total += o.iter().sum::<f64>();
            }
        }
        total
    }

    /// Image index and continuous texel coordinates (texel (i, j) centred at (i, j)) of
    /// direction `d` (need not be normalised).
    pub fn texel_of(&self, d: [f64; 3]) -> (usize, f64, f64) {
        let d = cube::normalize(d);
        let img = &self.images()[0];
        match self.layout {
            Layout::LatLong => {
                let (c, r) = latlong::texel_of(self.rows, img.width, img.height, d);
                (0, c, r)
            }
            Layout::AngularProbe => {
                let (x, y) = probe::texel_of(img.width, d);
                (0, x - 0.5, y - 0.5)
            }
            _ => {
                let (f, x, y) = cube::texel_of(img.width, d);
                (f, x - 0.5, y - 0.5)
            }
        }
    }

    /// Direction of continuous texel coordinates on image `image` (texel centres at
    /// integers), or None where the layout has no direction (outside the probe's disc).
    pub fn direction_of(&self, image: usize, x: f64, y: f64) -> Option<[f64; 3]> {
        let img = &self.images()[image];
        match self.layout {
            Layout::LatLong => {
                let theta =
                    latlong::row_theta(self.rows, img.height, y).clamp(0.0, std::f64::consts::PI);
                Some(latlong::direction(theta, latlong::column_phi(img.width, x)))
            }
            Layout::AngularProbe => probe::direction(img.width, x + 0.5, y + 0.5),
            _ => Some(cube::direction(image, img.width, x + 0.5, y + 0.5)),
        }
    }

    /// Radiance seen in direction `d`, interpolated bilinearly between texel centres.
    /// Lat-long wraps in u and clamps in v; cube faces clamp at face edges; the probe
    /// clamps at the image border.
    pub fn radiance(&self, d: [f64; 3]) -> [f32; 3] {
        let (k, x, y) = self.texel_of(d);
        let img = &self.images()[k];
        let wrap_x = self.layout == Layout::LatLong;
        bilinear(img, x, y, wrap_x)
    }

    /// Image and texel (column, row) nearest to direction `d`.
    pub fn nearest_texel(&self, d: [f64; 3]) -> (usize, usize, usize) {
        let (k, x, y) = self.texel_of(d);
        let img = &self.images()[k];
        let xi = if self.layout == Layout::LatLong {
            (x.round() as i64).rem_euclid(img.width as i64) as usize
        } else {
            (x.round().max(0.0) as usize).min(img.width - 1)
        };
        let yi = (y.round().max(0.0) as usize).min(img.height - 1);
        (k, xi, yi)
    }

    /// Images to write for this map in its own layout: one image (lat-long, probe, cross)
    /// or the six faces with their names.
    pub fn to_files(&self) -> Vec<(Option<&'static str>, RgbImage)> {
        match self.layout {
            Layout::LatLong | Layout::AngularProbe => vec![(None, self.images()[0].clone())],
            Layout::Faces => self
                .images()
                .iter()
                .enumerate()
                .map(|(f, img)| (Some(cube::FACE_NAMES[f]), img.clone()))
                .collect(),
            Layout::CrossHorizontal | Layout::CrossVertical => {
                let s = self.images()[0].width;
                let (cells, cols, rws) = if self.layout == Layout::CrossHorizontal {
                    (cube::CROSS_HORIZONTAL_CELLS, 4, 3)
                } else {
                    (cube::CROSS_VERTICAL_CELLS, 3, 4)
                };
                let mut out = RgbImage::new(cols * s, rws * s);
                for (f, &(cx, cy)) in cells.iter().enumerate() {
                    let face = &self.images()[f];
                    if self.layout == Layout::CrossVertical && f == 5 {
                        out.blit(&face.rotated_180(), cx * s, cy * s);
                    } else {
                        out.blit(face, cx * s, cy * s);
                    }
                }
                vec![(None, out)]
            }
        }
    }

    /// Resamples this map into `layout` with `size` (lat-long: width, height = width/2;
    /// probe: edge; cube layouts: face edge). Each output texel is the mean of bilinear
    /// lookups at k×k stratified points of the texel, k from the ratio of texel sizes
    /// (a box filter on the sphere).
    pub fn convert(&self, layout: Layout, size: usize, rows: LatLongRows) -> Result<EnvMap> {
        use rayon::prelude::*;
        let limits = crate::limits::current();
        if size == 0 || size as u64 > limits.max_side {
            return Err(Error::Invalid(format!(
                "output size {size} out of range 1..={} ({} raises it)",
                limits.max_side,
                crate::limits::name("max_side")
            )));
        }
        let s = size as u64;
        let texels = match layout {
            Layout::LatLong => s * (s / 2).max(1),
            Layout::AngularProbe => s * s,
            _ => 6 * s * s,
        };
        if texels > limits.max_texels {
            return Err(Error::Invalid(format!(
                "output size {size}: {texels} texels exceed the limit of {} ({} raises it)",
                limits.max_texels,
                crate::limits::name("max_texels")
            )));
        }
        let blank = |w: usize, h: usize| RgbImage::new(w, h);
        let mut target = match layout {
            Layout::LatLong => {
                if size < 2 {
                    return Err(Error::Invalid("lat-long width must be at least 2".into()));
                }
                EnvMap::latlong(blank(size, size / 2), rows)
            }
            Layout::AngularProbe => EnvMap::probe(blank(size, size))?,
            _ => EnvMap::cube((0..6).map(|_| blank(size, size)).collect(), layout)?,
        };
        // Supersampling, per target texel: enough points that each covers at most one
        // source texel *there* (the source's texels shrink towards a lat-long map's poles:
        // a count from the average texel sizes misses small lamps near the zenith).
        let geometry = target.clone();
        for (idx, img) in target.images_mut().iter_mut().enumerate() {
            let w = img.width;
            let mut row_dirs = vec![[0.0; 3]; w];
            let mut row_omegas = vec![0.0; w];
            let row_omega: Vec<Vec<f64>> = (0..img.height)
                .map(|y| {
                    geometry.row_geometry(idx, y, &mut row_dirs, &mut row_omegas);
                    row_omegas.clone()
                })
                .collect();
            img.pixels
                .par_chunks_mut(w)
                .enumerate()
                .for_each(|(y, row)| {
                    for (x, px) in row.iter_mut().enumerate() {
                        let centre = geometry.direction_of(idx, x as f64, y as f64);
                        let k = match centre.map(|d| self.texel_solid_angle_at(d)) {
                            Some(o) if o > 0.0 => {
                                ((row_omega[y][x] / o).sqrt().ceil() as usize).clamp(2, 32)
                            }
                            _ => 2,
                        };
                        let mut acc = [0f64; 3];
                        let mut n = 0usize;
                        for sy in 0..k {
                            for sx in 0..k {
                                let fx = x as f64 - 0.5 + (sx as f64 + 0.5) / k as f64;
                                let fy = y as f64 - 0.5 + (sy as f64 + 0.5) / k as f64;
                                if let Some(d) = geometry.direction_of(idx, fx, fy) {
                                    let v = self.radiance(d);
                                    for c in 0..3 {
                                        acc[c] += v[c] as f64;
                                    }
                                    n += 1;
                                }
                            }
                        }
                        if n > 0 {
                            *px = [
                                (acc[0] / n as f64) as f32,
                                (acc[1] / n as f64) as f32,
                                (acc[2] / n as f64) as f32,
                            ];
                        }
                    }
                });
        }
        Ok(target)
    }
}

/// Bilinear interpolation at continuous texel coordinates (centres at integers).
pub fn bilinear(img: &RgbImage, x: f64, y: f64, wrap_x: bool) -> [f32; 3] {
    let (w, h) = (img.width as i64, img.height as i64);
    // floor by truncation (x86-64's baseline has no rounding instruction: `f64::floor`
    // would be a libm call), the same value for every finite x.
    let floor = |v: f64| {
        let t = v as i64;
        t - (v < t as f64) as i64
    };
    let (x0, y0) = (floor(x), floor(y));
    let fx = (x - x0 as f64) as f32;
    let fy = (y - y0 as f64) as f32;
    // Wrapping without a division where the column is at most one width out.
    let cx = |x: i64| {
        if !wrap_x {
            x.clamp(0, w - 1) as usize
        } else if (0..w).contains(&x) {
            x as usize
        } else if (-w..0).contains(&x) {
            (x + w) as usize
        } else if (w..2 * w).contains(&x) {
            (x - w) as usize
        } else {
            x.rem_euclid(w) as usize
        }
    };
    let cy = |y: i64| y.clamp(0, h - 1) as usize;
    let (xa, xb, ya, yb) = (cx(x0), cx(x0 + 1), cy(y0), cy(y0 + 1));
    let p00 = img.get(xa, ya);
    let p10 = img.get(xb, ya);
    let p01 = img.get(xa, yb);
    let p11 = img.get(xb, yb);
    let mut out = [0f32; 3];
    for c in 0..3 {
        let top = p00[c] + (p10[c] - p00[c]) * fx;
        let bot = p01[c] + (p11[c] - p01[c]) * fx;
        out[c] = top + (bot - top) * fy;
    }
    out
}

const FACE_EXTENSIONS: [&str; 6] = ["hdr", "exr", "pfm", "png", "jpg", "jpeg"];

/// The file of each face: `{face}` substituted, or `DIR/px.<ext>` with a known extension.
fn face_paths(path: &Path) -> Result<Vec<PathBuf>> {
    let pattern = path.to_string_lossy();
    if pattern.contains("{face}") {
        return Ok(cube::FACE_NAMES
            .iter()
            .map(|f| PathBuf::from(pattern.replace("{face}", f)))
            .collect());
    }
    if !path.is_dir() {
        return Err(Error::layout(
            path,
            "layout 'faces' needs a directory or a path containing {face}",
        ));
    }
    cube::FACE_NAMES
        .iter()
        .map(|f| {
            FACE_EXTENSIONS
                .iter()
                .map(|e| path.join(format!("{f}.{e}")))
                .find(|p| crate::files::is_file(p))
                .ok_or_else(|| {
                    Error::layout(
                        path,
                        format!("face {f} is missing (looked for {f}.hdr/.exr/.pfm/.png/.jpg)"),
                    )
                })
        })
        .collect()
}

fn load_faces(path: &Path) -> Result<Loaded> {
    let paths = face_paths(path)?;
    let mut faces = Vec::with_capacity(6);
    let mut invalid = 0;
    for (f, p) in paths.iter().enumerate() {
        if !crate::files::is_file(p) {
            return Err(Error::layout(
                p,
                format!("face {} is missing", cube::FACE_NAMES[f]),
            ));
        }
        let d = decode::load(p)?;
        let img = d.image;
        invalid += d.invalid_texels;
        if img.width != img.height {
            return Err(Error::layout(
                p,
                format!("face is {}x{}, not square", img.width, img.height),
            ));
        }
        if let Some(first) = faces.first() {
            let first: &RgbImage = first;
            if img.width != first.width {
                return Err(Error::layout(
                    p,
                    format!(
                        "face is {}x{}, but {} is {}x{}",
                        img.width,
                        img.height,
                        paths[0].display(),
                        first.width,
                        first.height
                    ),
                ));
            }
        }
        faces.push(img);
    }
    let s = faces[0].width;
    let env = EnvMap::cube(faces, Layout::Faces)?;
    Ok(Loaded {
        env,
        invalid_texels: invalid,
        width: s,
        height: s,
    })
}
