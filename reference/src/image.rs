//! A whole frame of one step in f64: every pixel centre's fragment shaded by the
//! step's reference formulas, textures filtered at the level of detail the GPU's 2×2
//! pixel quads give, and a mask of the interior pixels that a comparison can trust.

use glam::{DVec2, DVec3};

use super::input::CLEAR_COLOUR;
use super::raster::perspective_weights;
use super::sampling::{lod_2d, CubeMap, MipTexture};
use super::scene::{Scene, Surface};
use super::shading::{self, Formulas, FragmentInput, Textures, Uniforms, Value};

/// One reference pixel covered by the model or the light marker.
#[derive(Clone, Copy, Debug)]
pub struct ReferencePixel {
    /// The value with GL's exact level of detail.
    pub colour: DVec3,
    /// The lowest and highest values for any level of detail GL allows (see
    /// [`LOD_SLACK`](super::sampling::LOD_SLACK)); equal to `colour` where no mipmapped texture is read.
    pub range: [DVec3; 2],
    pub alpha: f64,
    /// Its value depends on a mipmapped texture lookup (a texture of more than one
    /// texel, or the environment map).
    pub filtered: bool,
}

/// A reference frame, row 0 at the top; `None` is the clear colour.
pub struct ReferenceImage {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<Option<ReferencePixel>>,
}

impl ReferenceImage {
    pub fn colour(&self, i: usize) -> DVec3 {
        self.pixels[i].map_or(CLEAR_COLOUR.as_dvec3(), |p| p.colour)
    }
}

/// The fragment shader's input at point `p` of a triangle's plane (inside it or not,
/// as for the helper pixels of a quad), perspective-correct.
pub fn fragment_input(scene: &Scene, triangle: usize, p: DVec2) -> FragmentInput {
    let t = scene.triangles[triangle];
    let v = t.map(|i| &scene.vertices[i]);
    let w = perspective_weights([&v[0].screen, &v[1].screen, &v[2].screen], p);
    FragmentInput {
        view_space_normal: v[0].view_space_normal * w.x
            + v[1].view_space_normal * w.y
            + v[2].view_space_normal * w.z,
        view_space_position: v[0].view_space_position * w.x
            + v[1].view_space_position * w.y
            + v[2].view_space_position * w.z,
        tex_coord: v[0].tex_coord * w.x + v[1].tex_coord * w.y + v[2].tex_coord * w.z,
    }
}

/// The centres of a pixel's 2×2 quad that give its derivatives: the quad's first pixel
/// and its neighbours one to the right and one up. Quads are aligned in GL's window
/// coordinates (y up), so the first pixel is the quad's lower left.
fn quad_points(x: u32, y: u32, height: u32) -> [DVec2; 3] {
    let gl_y = height - 1 - y;
    let (qx, q_gl_y) = (x & !1, gl_y & !1);
    let row = (height - 1 - q_gl_y) as f64;
    let origin = DVec2::new(qx as f64 + 0.5, row + 0.5);
    [origin, origin + DVec2::X, origin - DVec2::Y]
}

/// Which value a lookup returns: GL's exact one, or the lowest or highest one any level
/// of detail within [`LOD_SLACK`](super::sampling::LOD_SLACK) gives. The steps' colours never decrease as a texture
/// value grows, so the lowest lookups give the lowest colour, and the highest the highest.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lookup {
    Exact,
    Lowest,
    Highest,
}

/// The texture lookups of one fragment at the levels of detail its derivatives give
/// (zero derivatives, as for a point, give level 0 with bilinear filtering).
pub struct FilteredTextures<'a> {
    pub diffuse: &'a MipTexture,
    pub specular: &'a MipTexture,
    /// d(uv)/dx and d(uv)/dy.
    pub tex_coord_derivatives: [DVec2; 2],
    pub environment: &'a CubeMap,
    /// d(reflection direction)/dx and /dy.
    pub reflection_derivatives: [DVec3; 2],
    pub lookup: Lookup,
}

impl FilteredTextures<'_> {
    fn pick(&self, exact: impl Fn() -> DVec3, range: impl Fn() -> [DVec3; 2]) -> DVec3 {
        match self.lookup {
            Lookup::Exact => exact(),
            Lookup::Lowest => range()[0],
            Lookup::Highest => range()[1],
        }
    }

    fn sample_2d(&self, texture: &MipTexture, uv: DVec2) -> DVec3 {
        let [ddx, ddy] = self.tex_coord_derivatives;
        let lod = lod_2d(ddx, ddy, texture.size());
        self.pick(|| texture.sample(uv, lod), || texture.sample_range(uv, lod))
    }
}

impl Textures for FilteredTextures<'_> {
    fn diffuse(&self, uv: DVec2) -> DVec3 {
        self.sample_2d(self.diffuse, uv)
    }

    fn specular(&self, uv: DVec2) -> DVec3 {
        self.sample_2d(self.specular, uv)
    }

    fn environment(&self, direction: DVec3) -> DVec3 {
        let [ddx, ddy] = self.reflection_derivatives;
        let env = self.environment;
        let lod = env.lod(direction, ddx, ddy);
        self.pick(
            || env.sample(direction, lod),
            || env.sample_range(direction, lod),
        )
    }
}

/// Step `step`'s frame as the reference computes it.
pub fn render(scene: &Scene, step: usize, formulas: Formulas) -> ReferenceImage {
    let (width, height) = (scene.width, scene.height);
    let mut pixels = Vec::with_capacity((width * height) as usize);
    for y in 0..height {
        for x in 0..width {
            let hit = scene.coverage().at(x as i64, y as i64);
            pixels.push(
                hit.map(|hit| {
                    shade_pixel(scene, step, formulas, hit.triangle, x, y, &mut |_, _| {})
                }),
            );
        }
    }
    ReferenceImage {
        width,
        height,
        pixels,
    }
}

/// One pixel's value where it sees `triangle`, handing `record` the shader's terms with
/// GL's exact level of detail (see [`shading::shade_recorded`]).
pub fn shade_pixel(
    scene: &Scene,
    step: usize,
    formulas: Formulas,
    triangle: usize,
    x: u32,
    y: u32,
    record: &mut impl FnMut(&'static str, Value),
) -> ReferencePixel {
    let (material, diffuse, specular) = match scene.surface_of(triangle) {
        Surface::Unlit { colour } => {
            return ReferencePixel {
                colour: *colour,
                range: [*colour; 2],
                alpha: 1.0,
                filtered: false,
            }
        }
        Surface::Shaded {
            material,
            diffuse_texture,
            specular_texture,
            ..
        } => (
            material,
            scene.texture(diffuse_texture),
            scene.texture(specular_texture),
        ),
    };
    let uniforms: Uniforms = scene.uniforms(material);
    let centre = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
    let input = fragment_input(scene, triangle, centre);
    let quad = quad_points(x, y, scene.height).map(|p| fragment_input(scene, triangle, p));
    let tex_coord_derivatives = [
        quad[1].tex_coord - quad[0].tex_coord,
        quad[2].tex_coord - quad[0].tex_coord,
    ];
    let reflection_derivatives = if step >= 8 {
        let r = quad.map(|q| shading::world_space_reflection_dir(&q, &uniforms, formulas));
        [r[1] - r[0], r[2] - r[0]]
    } else {
        [DVec3::ZERO; 2]
    };
    let textures = |lookup| FilteredTextures {
        diffuse,
        specular,
        tex_coord_derivatives,
        environment: scene.environment_for(step),
        reflection_derivatives,
        lookup,
    };
    let shade = |lookup| shading::shade(step, formulas, &input, &uniforms, &textures(lookup));
    let uses_texture = |t: &MipTexture| t.levels.len() > 1;
    let filtered =
        step >= 8 || (step != 2 && uses_texture(diffuse)) || (step >= 5 && uses_texture(specular));
    let exact = textures(Lookup::Exact);
    let colour = shading::shade_recorded(step, formulas, &input, &uniforms, &exact, record);
    let range = if filtered {
        [shade(Lookup::Lowest), shade(Lookup::Highest)]
    } else {
        [colour; 2]
    };
    ReferencePixel {
        colour,
        range,
        alpha: material.alpha,
        filtered,
    }
}

/// Pixels whose value does not depend on how GL resolves an edge: all eight
/// neighbours show the same surface, with a normal within 25° and a view depth within
/// 3%; or all eight and the pixel itself show the background. The rest are silhouettes,
/// creases and depth steps, where f32 and f64 can pick different triangles.
pub fn interior_mask(scene: &Scene) -> Vec<bool> {
    let (w, h) = (scene.width as i64, scene.height as i64);
    let centre_input = |x: i64, y: i64| {
        scene.coverage().at(x, y).map(|hit| {
            let p = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
            (hit.triangle, fragment_input(scene, hit.triangle, p))
        })
    };
    let inputs: Vec<Option<(usize, FragmentInput)>> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| centre_input(x, y))
        .collect();
    let at = |x: i64, y: i64| -> Option<Option<&(usize, FragmentInput)>> {
        (x >= 0 && y >= 0 && x < w && y < h).then(|| inputs[(y * w + x) as usize].as_ref())
    };
    let similar = |a: &(usize, FragmentInput), b: &(usize, FragmentInput)| {
        let same_surface = scene.triangle_surfaces[a.0] == scene.triangle_surfaces[b.0];
        let (na, nb) = (
            a.1.view_space_normal.normalize(),
            b.1.view_space_normal.normalize(),
        );
        let (za, zb) = (a.1.view_space_position.z, b.1.view_space_position.z);
        same_surface && na.dot(nb) > 25f64.to_radians().cos() && (za - zb).abs() < 0.03 * za.abs()
    };
    let mut mask = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let here = inputs[(y * w + x) as usize].as_ref();
            let mut interior = true;
            for (dx, dy) in (-1..=1).flat_map(|dy| (-1..=1).map(move |dx| (dx, dy))) {
                interior &= match (here, at(x + dx, y + dy)) {
                    (_, None) => false, // the image border
                    (None, Some(None)) => true,
                    (Some(a), Some(Some(b))) => similar(a, b),
                    _ => false,
                };
            }
            mask.push(interior);
        }
    }
    mask
}
