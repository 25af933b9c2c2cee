//! Texture sampling as GL does it for the lab's textures, in f64: sRGB decode before
//! filtering, a box-filtered mip chain stored as sRGB8 (what Mesa's `glGenerateMipmap`
//! makes), LINEAR_MIPMAP_LINEAR with REPEAT for 2D textures, and seamless cube maps
//! with GL's face selection and (s, t) convention.

use std::path::Path;

use anyhow::{bail, Context as _, Result};
use glam::{DVec2, DVec3};

use super::faces;
use super::srgb::{decoded, srgb_code_fast};
pub use super::srgb::{linear_to_srgb, srgb_code, srgb_to_linear};

/// One mip level: its texels as the sRGB8 codes the GPU stores, row 0 first.
#[derive(Clone, Debug)]
pub struct Level {
    pub width: usize,
    pub height: usize,
    pub codes: Vec<[u8; 3]>,
}

impl Level {
    /// A texel, linear.
    fn texel(&self, i: usize, j: usize) -> DVec3 {
        let table = decoded();
        let [r, g, b] = self.codes[j * self.width + i];
        DVec3::new(table[r as usize], table[g as usize], table[b as usize])
    }

    /// The next smaller level: each texel the mean of a 2×2 block in linear space,
    /// then stored as sRGB8 again, as the GPU renders each level into an SRGB8 image.
    fn halved(&self) -> Level {
        let (width, height) = ((self.width / 2).max(1), (self.height / 2).max(1));
        let mut codes = Vec::with_capacity(width * height);
        for j in 0..height {
            for i in 0..width {
                let (i0, j0) = (2 * i, 2 * j);
                let (i1, j1) = ((i0 + 1).min(self.width - 1), (j0 + 1).min(self.height - 1));
                let mean = (self.texel(i0, j0)
                    + self.texel(i1, j0)
                    + self.texel(i0, j1)
                    + self.texel(i1, j1))
                    * 0.25;
                codes.push(mean.to_array().map(srgb_code_fast));
            }
        }
        Level {
            width,
            height,
            codes,
        }
    }

    /// A level of one colour.
    fn uniform(code: u8) -> Level {
        Level {
            width: 1,
            height: 1,
            codes: vec![[code; 3]],
        }
    }
}

/// A mipmapped sRGB texture.
#[derive(Clone, Debug)]
pub struct MipTexture {
    pub levels: Vec<Level>,
}

impl MipTexture {
    /// From sRGB RGB(A)8 rows in the order GL receives them (row 0 is t = 0).
    pub fn from_srgb_rows(image: &image::RgbaImage) -> MipTexture {
        let codes = image.pixels().map(|p| [p[0], p[1], p[2]]).collect();
        let mut levels = vec![Level {
            width: image.width() as usize,
            height: image.height() as usize,
            codes,
        }];
        while let Some(last) = levels.last().filter(|l| l.width > 1 || l.height > 1) {
            let next = last.halved();
            levels.push(next);
        }
        MipTexture { levels }
    }

    /// A colour map as the lab loads it: the image's bottom row is t = 0 (OBJ texture
    /// coordinates have v = 0 at the bottom, image files store the top row first).
    pub fn load_colour_map(path: &Path) -> Result<MipTexture> {
        let mut image = read_image(path)?;
        image::imageops::flip_vertical_in_place(&mut image);
        Ok(MipTexture::from_srgb_rows(&image))
    }

    /// The lab's 1×1 white default texture.
    pub fn white() -> MipTexture {
        MipTexture {
            levels: vec![Level::uniform(255)],
        }
    }

    pub fn size(&self) -> DVec2 {
        DVec2::new(self.levels[0].width as f64, self.levels[0].height as f64)
    }

    /// Bilinear filtering of one level with REPEAT wrapping.
    fn bilinear(&self, level: usize, uv: DVec2) -> DVec3 {
        let l = &self.levels[level];
        let wrap = |i: i64, n: usize| i.rem_euclid(n as i64) as usize;
        let x = uv.x * l.width as f64 - 0.5;
        let y = uv.y * l.height as f64 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (a, b) = (x - x0, y - y0);
        let (i0, j0) = (x0 as i64, y0 as i64);
        let texel = |di: i64, dj: i64| l.texel(wrap(i0 + di, l.width), wrap(j0 + dj, l.height));
        let top = texel(0, 0) * (1.0 - a) + texel(1, 0) * a;
        let bottom = texel(0, 1) * (1.0 - a) + texel(1, 1) * a;
        top * (1.0 - b) + bottom * b
    }

    /// GL's LINEAR_MIPMAP_LINEAR at level of detail `lod` (magnification is LINEAR).
    pub fn sample(&self, uv: DVec2, lod: f64) -> DVec3 {
        if !uv.is_finite() {
            return DVec3::NAN;
        }
        blend_levels(lod, self.levels.len(), |level| self.bilinear(level, uv))
    }

    /// The lowest and highest values [`sample`](Self::sample) can give for a level of
    /// detail within [`LOD_SLACK`] of `lod`.
    pub fn sample_range(&self, uv: DVec2, lod: f64) -> [DVec3; 2] {
        if self.levels.len() == 1 {
            let v = self.sample(uv, lod);
            return [v, v];
        }
        range_over_lods(lod, self.levels.len(), |l| self.sample(uv, l))
    }
}

/// Minification blends the two nearest levels; magnification (lod ≤ 0) uses level 0.
fn blend_levels(lod: f64, level_count: usize, sample: impl Fn(usize) -> DVec3) -> DVec3 {
    if lod.is_nan() || lod <= 0.0 {
        return sample(0);
    }
    let d = lod.min((level_count - 1) as f64);
    let lower = d.floor() as usize;
    let upper = (lower + 1).min(level_count - 1);
    let t = d - lower as f64;
    sample(lower) * (1.0 - t) + sample(upper) * t
}

/// How far an implementation's level of detail may be from GL's exact formula: GL lets
/// it approximate ρ by anything from max(|∂u/∂x|, |∂v/∂x|) to |∂u/∂x| + |∂v/∂x|, a
/// factor of √2 either way of the exact length, which is half a mip level.
pub const LOD_SLACK: f64 = 0.5;

/// How far a filtered lookup may be from exact arithmetic on the level's texels: GL
/// leaves the filter's precision to the implementation (llvmpipe's base-level bilinear
/// lookups of the sky are up to 1.2e-3 off): one 8-bit step of linear value.
pub const FILTER_PRECISION: f64 = 1.0 / 255.0;

/// How many 8-bit sRGB codes a generated mip level k may be off per level below 0:
/// GL requires no particular filter or rounding from `glGenerateMipmap`.
pub const GENERATED_LEVEL_CODES_PER_LEVEL: f64 = 1.0;

/// The range of values a lookup can return at a level of detail within
/// [`LOD_SLACK`] of `lod`, per channel. The value is piecewise linear in the level of
/// detail, so the extremes are at the ends of the range and at whole levels inside it.
/// The range then grows by [`FILTER_PRECISION`], and where generated levels take part
/// by k 8-bit sRGB steps for level k: GL requires no particular filter or rounding
/// from `glGenerateMipmap`, each reduction may round its sRGB encode by a code, and
/// the roundings add up (llvmpipe's sky levels 1 to 8 are up to 1, 2, 3, 2, 3, 3, 2, 1
/// codes off the exactly rounded box filter).
fn range_over_lods(lod: f64, level_count: usize, sample: impl Fn(f64) -> DVec3) -> [DVec3; 2] {
    let (from, to) = (lod - LOD_SLACK, lod + LOD_SLACK);
    let mut candidates = vec![from, to];
    candidates
        .extend((from.ceil().max(0.0) as usize..=to.floor().max(0.0) as usize).map(|l| l as f64));
    let (mut low, mut high) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for candidate in candidates {
        let v = sample(candidate);
        if v.is_nan() {
            return [DVec3::NAN; 2];
        }
        low = low.min(v);
        high = high.max(v);
    }
    let deepest_level = to.ceil().clamp(0.0, (level_count - 1) as f64);
    let widen = |v: f64, sign: f64| {
        v + sign
            * (FILTER_PRECISION
                + GENERATED_LEVEL_CODES_PER_LEVEL * deepest_level * one_srgb_step(v))
    };
    [
        low.to_array().map(|v| widen(v, -1.0)).into(),
        high.to_array().map(|v| widen(v, 1.0)).into(),
    ]
}

/// The linear size of one 8-bit sRGB step at a linear value.
fn one_srgb_step(value: f64) -> f64 {
    let c = linear_to_srgb(value) + 1.0 / 255.0;
    let up = if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    };
    up - value.clamp(0.0, 1.0)
}

/// The level of detail of a 2D lookup whose coordinates change by `ddx` and `ddy` per
/// pixel: log2 of the longer footprint side in texels (GL's scale factor ρ).
pub fn lod_2d(ddx: DVec2, ddy: DVec2, size: DVec2) -> f64 {
    let rho = (ddx * size).length().max((ddy * size).length());
    rho.log2()
}

pub fn read_image(path: &Path) -> Result<image::RgbaImage> {
    Ok(image::open(path)
        .with_context(|| format!("reference: cannot read {}", path.display()))?
        .to_rgba8())
}

/// A point of face `face` at face coordinates s, t in [0, 1] (t = 0 is the image's
/// top row), as a direction: the table in common/scene/assets/README.md.
fn face_direction(face: usize, s: f64, t: f64) -> DVec3 {
    let (sc, tc) = (2.0 * s - 1.0, 2.0 * t - 1.0);
    match face {
        0 => DVec3::new(1.0, -tc, -sc),
        1 => DVec3::new(-1.0, -tc, sc),
        2 => DVec3::new(sc, 1.0, tc),
        3 => DVec3::new(sc, -1.0, -tc),
        4 => DVec3::new(sc, -tc, 1.0),
        _ => DVec3::new(-sc, -tc, -1.0),
    }
}

/// GL's face selection (the major axis) for a direction.
pub fn cube_face(r: DVec3) -> usize {
    let a = r.abs();
    if a.x >= a.y && a.x >= a.z {
        if r.x >= 0.0 {
            0
        } else {
            1
        }
    } else if a.y >= a.z {
        if r.y >= 0.0 {
            2
        } else {
            3
        }
    } else if r.z >= 0.0 {
        4
    } else {
        5
    }
}

/// Face coordinates (s, t) in [0, 1] of a direction projected onto `face`'s plane,
/// GL's table: +X (−z, −y), −X (z, −y), +Y (x, z), −Y (x, −z), +Z (x, −y), −Z (−x, −y).
pub fn face_coordinates(face: usize, r: DVec3) -> DVec2 {
    let (sc, tc, ma) = match face {
        0 => (-r.z, -r.y, r.x),
        1 => (r.z, -r.y, r.x),
        2 => (r.x, r.z, r.y),
        3 => (r.x, -r.z, r.y),
        4 => (r.x, -r.y, r.z),
        _ => (-r.x, -r.y, r.z),
    };
    let m = ma.abs();
    DVec2::new((sc / m + 1.0) * 0.5, (tc / m + 1.0) * 0.5)
}

/// A cube map: six mipmapped sRGB faces used as stored (row 0 at the top).
#[derive(Clone, Debug)]
pub struct CubeMap {
    pub faces: Vec<MipTexture>,
}

impl CubeMap {
    /// The six face files of a folder, posx … negz, by [`faces::face_file`]'s rule
    /// (the lab's); where a face has none, the `.png` it would be.
    pub fn face_paths(folder: &Path) -> Vec<std::path::PathBuf> {
        (faces::CUBE_FACES.iter())
            .map(|face| match faces::face_file(folder, face) {
                Ok(file) => file.path,
                Err(_) => folder.join(format!("{face}.png")),
            })
            .collect()
    }

    /// A folder with posx … negz, .png or .jpg, each face by [`faces::face_file`].
    pub fn load(folder: &Path) -> Result<CubeMap> {
        let mut loaded = Vec::new();
        for face in faces::CUBE_FACES {
            let path = match faces::face_file(folder, face) {
                Ok(file) => file.path,
                Err(faces::FaceProblem::NoFolder) => {
                    bail!(
                        "reference: cube map folder {} cannot be read",
                        folder.display()
                    )
                }
                Err(problem) => bail!("reference: {problem}"),
            };
            loaded.push(MipTexture::from_srgb_rows(&read_image(&path)?));
        }
        Ok(CubeMap { faces: loaded })
    }

    /// A 1×1 black cube map, for a scene whose cube map is not loaded.
    pub fn black() -> CubeMap {
        let black = MipTexture {
            levels: vec![Level::uniform(0)],
        };
        CubeMap {
            faces: vec![black; 6],
        }
    }

    pub fn size(&self) -> f64 {
        self.faces[0].levels[0].width as f64
    }

    /// A texel of a level, seamless: a texel beyond a face's edge is taken from the
    /// face the direction through its centre selects (TEXTURE_CUBE_MAP_SEAMLESS).
    fn texel(&self, face: usize, level: usize, i: i64, j: i64) -> DVec3 {
        let n = self.faces[face].levels[level].width as i64;
        let (mut face, mut i, mut j) = (face, i, j);
        if i < 0 || j < 0 || i >= n || j >= n {
            let d = face_direction(
                face,
                (i as f64 + 0.5) / n as f64,
                (j as f64 + 0.5) / n as f64,
            );
            face = cube_face(d);
            let st = face_coordinates(face, d);
            i = ((st.x * n as f64).floor() as i64).clamp(0, n - 1);
            j = ((st.y * n as f64).floor() as i64).clamp(0, n - 1);
        }
        self.faces[face].levels[level].texel(i as usize, j as usize)
    }

    fn bilinear(&self, face: usize, level: usize, st: DVec2) -> DVec3 {
        let n = self.faces[face].levels[level].width as f64;
        let (x, y) = (st.x * n - 0.5, st.y * n - 0.5);
        let (x0, y0) = (x.floor(), y.floor());
        let (a, b) = (x - x0, y - y0);
        let (i0, j0) = (x0 as i64, y0 as i64);
        let texel = |di: i64, dj: i64| self.texel(face, level, i0 + di, j0 + dj);
        let top = texel(0, 0) * (1.0 - a) + texel(1, 0) * a;
        let bottom = texel(0, 1) * (1.0 - a) + texel(1, 1) * a;
        top * (1.0 - b) + bottom * b
    }

    /// `texture(environmentCubeTexture, r)` at level of detail `lod`. A zero or
    /// non-finite direction selects no face: undefined, NaN here.
    pub fn sample(&self, r: DVec3, lod: f64) -> DVec3 {
        if !r.is_finite() || r == DVec3::ZERO {
            return DVec3::NAN;
        }
        let face = cube_face(r);
        let st = face_coordinates(face, r);
        let levels = self.faces[face].levels.len();
        blend_levels(lod, levels, |level| self.bilinear(face, level, st))
    }

    /// The lowest and highest values [`sample`](Self::sample) can give for a level of
    /// detail within [`LOD_SLACK`] of `lod`.
    pub fn sample_range(&self, r: DVec3, lod: f64) -> [DVec3; 2] {
        range_over_lods(lod, self.faces[0].levels.len(), |l| self.sample(r, l))
    }

    /// The level of detail for direction `r` changing by `ddx`, `ddy` per pixel: the
    /// footprint of the change in face coordinates on `r`'s face, in texels.
    pub fn lod(&self, r: DVec3, ddx: DVec3, ddy: DVec3) -> f64 {
        if !r.is_finite() || r == DVec3::ZERO {
            return 0.0;
        }
        let face = cube_face(r);
        let st = face_coordinates(face, r);
        let dx = face_coordinates(face, r + ddx) - st;
        let dy = face_coordinates(face, r + ddy) - st;
        lod_2d(dx, dy, DVec2::splat(self.size()))
    }
}
