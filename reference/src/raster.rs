//! An f64 rasterizer with GL's conventions: the lab's camera (orbit, look-at, 45°
//! perspective) built here from the settings' numbers, pixel centres at (x + ½, y + ½),
//! back faces (clockwise on screen) culled, depth test LEQUAL, and perspective-correct
//! interpolation. Edge pixels are not resolved by GL's fill rule: the comparison
//! excludes them. The reference does not clip: a triangle with a corner behind the eye
//! is left out (GL would draw its part in front of the near plane).

use glam::{DMat3, DMat4, DVec2, DVec3, DVec4};

/// `RotY(yaw)·RotX(pitch)·(0, 0, distance)` with the lab's own rotations (docs/conventions.md):
/// RotY has rows [cos, 0, −sin], [0, 1, 0], [sin, 0, cos]; RotX rows [1, 0, 0],
/// [0, cos, −sin], [0, sin, cos]. The camera sits at this offset from the world origin,
/// the light at this offset from the model's centre.
pub fn orbit_offset(yaw_deg: f64, pitch_deg: f64, distance: f64) -> DVec3 {
    let (yaw, pitch) = (yaw_deg.to_radians(), pitch_deg.to_radians());
    // RotX(pitch)·(0, 0, d) = (0, −d sin pitch, d cos pitch); then RotY(yaw).
    let (y, z) = (-distance * pitch.sin(), distance * pitch.cos());
    DVec3::new(-z * yaw.sin(), y, z * yaw.cos())
}

/// A right-handed look-at: the eye at the origin looking down −z, y up.
pub fn look_at(eye: DVec3, target: DVec3, up: DVec3) -> DMat4 {
    let forward = (target - eye).normalize();
    let side = forward.cross(up).normalize();
    let up = side.cross(forward);
    let rotation = DMat3::from_cols(side, up, -forward).transpose();
    let translation = -(rotation * eye);
    DMat4::from_cols(
        rotation.x_axis.extend(0.0),
        rotation.y_axis.extend(0.0),
        rotation.z_axis.extend(0.0),
        translation.extend(1.0),
    )
}

/// GL's perspective projection (clip z in [−w, w]).
pub fn perspective(fov_y_deg: f64, aspect: f64, near: f64, far: f64) -> DMat4 {
    let f = 1.0 / (fov_y_deg.to_radians() * 0.5).tan();
    DMat4::from_cols(
        DVec4::new(f / aspect, 0.0, 0.0, 0.0),
        DVec4::new(0.0, f, 0.0, 0.0),
        DVec4::new(0.0, 0.0, (far + near) / (near - far), -1.0),
        DVec4::new(0.0, 0.0, 2.0 * far * near / (near - far), 0.0),
    )
}

/// The inverse transpose of a matrix's upper 3×3: how it transforms normals.
pub fn normal_matrix(model_to_view: DMat4) -> DMat3 {
    DMat3::from_mat4(model_to_view).inverse().transpose()
}

/// A vertex after the vertex shader and the viewport transform.
#[derive(Clone, Copy, Debug)]
pub struct ScreenVertex {
    /// Window x to the right and y downwards (row 0 at the top), in pixels.
    pub window: DVec2,
    /// Normalized device depth in [−1, 1].
    pub depth: f64,
    /// 1 / clip w, for perspective-correct interpolation.
    pub inv_w: f64,
    /// Clip w ≤ 0: the vertex is at or behind the eye's plane, and its window
    /// position means nothing.
    pub behind_eye: bool,
}

impl ScreenVertex {
    /// Projects a clip-space position into a `width`×`height` viewport.
    pub fn from_clip(clip: DVec4, width: u32, height: u32) -> ScreenVertex {
        let ndc = clip.truncate() / clip.w;
        ScreenVertex {
            window: DVec2::new(
                (ndc.x + 1.0) * 0.5 * width as f64,
                (1.0 - ndc.y) * 0.5 * height as f64,
            ),
            depth: ndc.z,
            inv_w: 1.0 / clip.w,
            behind_eye: clip.w <= 0.0 || clip.w.is_nan(),
        }
    }
}

/// The visible triangle at a pixel centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Index into the rasterized triangles.
    pub triangle: usize,
    pub depth: f64,
}

/// Which triangle each pixel centre sees, row 0 at the top.
pub struct Coverage {
    pub width: u32,
    pub height: u32,
    pub hits: Vec<Option<Hit>>,
}

impl Coverage {
    pub fn at(&self, x: i64, y: i64) -> Option<Hit> {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 {
            return None;
        }
        self.hits[(y * self.width as i64 + x) as usize]
    }
}

/// Twice the signed area of a triangle on screen, positive when it winds clockwise
/// on the y-down screen, that is counter-clockwise in GL's y-up window: a front face.
fn signed_area(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    let (ab, ac) = (b - a, c - a);
    ab.y * ac.x - ab.x * ac.y
}

/// Screen-space (linear) barycentric weights of point `p`, also outside the triangle.
pub fn screen_barycentrics(v: [&ScreenVertex; 3], p: DVec2) -> DVec3 {
    let area = signed_area(v[0].window, v[1].window, v[2].window);
    DVec3::new(
        signed_area(p, v[1].window, v[2].window),
        signed_area(v[0].window, p, v[2].window),
        signed_area(v[0].window, v[1].window, p),
    ) / area
}

/// Perspective-correct weights for the attributes at point `p` of the triangle's plane.
pub fn perspective_weights(v: [&ScreenVertex; 3], p: DVec2) -> DVec3 {
    let b = screen_barycentrics(v, p);
    let w = DVec3::new(b.x * v[0].inv_w, b.y * v[1].inv_w, b.z * v[2].inv_w);
    w / (w.x + w.y + w.z)
}

/// Whether the reference draws a triangle: front-facing, not degenerate, in front of
/// the eye.
fn drawn(v: [&ScreenVertex; 3]) -> bool {
    !v.iter().any(|v| v.behind_eye) && signed_area(v[0].window, v[1].window, v[2].window) > 0.0
}

/// The depth at which a drawn triangle covers pixel centre `centre`, if it does.
fn depth_at(v: [&ScreenVertex; 3], centre: DVec2) -> Option<f64> {
    let b = screen_barycentrics(v, centre);
    if b.min_element() < 0.0 {
        return None;
    }
    // Window depth is affine on screen: linear weights, not perspective ones.
    let depth = b.x * v[0].depth + b.y * v[1].depth + b.z * v[2].depth;
    // Outside the near and far planes: clipped.
    (-1.0..=1.0).contains(&depth).then_some(depth)
}

/// The triangle a pixel centre sees among `triangles` drawn in order, LEQUAL: what
/// [`rasterize`] gives at that pixel, without the rest of the frame.
pub fn hit_at<'a>(
    triangles: impl Iterator<Item = [&'a ScreenVertex; 3]>,
    centre: DVec2,
) -> Option<Hit> {
    let mut hit: Option<Hit> = None;
    for (index, v) in triangles.enumerate() {
        if !drawn(v) {
            continue;
        }
        if let Some(depth) = depth_at(v, centre) {
            if hit.is_none_or(|hit| depth <= hit.depth) {
                hit = Some(Hit {
                    triangle: index,
                    depth,
                });
            }
        }
    }
    hit
}

/// Rasterizes front-facing triangles in order with a LEQUAL depth test.
pub fn rasterize(
    vertices: &[ScreenVertex],
    triangles: &[[usize; 3]],
    width: u32,
    height: u32,
) -> Coverage {
    let mut hits: Vec<Option<Hit>> = vec![None; (width * height) as usize];
    for (index, t) in triangles.iter().enumerate() {
        let v = [&vertices[t[0]], &vertices[t[1]], &vertices[t[2]]];
        if !drawn(v) {
            continue; // back-facing, degenerate or behind the eye
        }
        let lo = v[0].window.min(v[1].window).min(v[2].window);
        let hi = v[0].window.max(v[1].window).max(v[2].window);
        let x0 = (lo.x - 0.5).ceil().max(0.0) as u32;
        let y0 = (lo.y - 0.5).ceil().max(0.0) as u32;
        let x1 = ((hi.x - 0.5).floor() as i64).min(width as i64 - 1);
        let y1 = ((hi.y - 0.5).floor() as i64).min(height as i64 - 1);
        for y in y0 as i64..=y1 {
            for x in x0 as i64..=x1 {
                let centre = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                let Some(depth) = depth_at(v, centre) else {
                    continue;
                };
                let slot = &mut hits[(y as u32 * width + x as u32) as usize];
                if slot.is_none_or(|hit| depth <= hit.depth) {
                    *slot = Some(Hit {
                        triangle: index,
                        depth,
                    });
                }
            }
        }
    }
    Coverage {
        width,
        height,
        hits,
    }
}
