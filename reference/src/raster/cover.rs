//! Which triangle a pixel centre sees. Each triangle is set up in homogeneous window
//! coordinates (Olano and Greer's 2D homogeneous rasterization): its edge functions
//! come without a division by a vertex's w, so a triangle with a corner behind the eye
//! still has exact edges, and the point of the triangle seen through a pixel centre
//! comes with its clip z and w. Keeping that point only where −w ≤ z ≤ w is clipping
//! the triangle against the near and far planes in clip space, as GL does; the side
//! planes need no clipping, since every pixel centre lies inside the viewport.
//!
//! A pixel centre on an edge is decided by the fill rule ([`fill_rule_draws`]). The
//! GPU's vertex arithmetic is f32 and it snaps vertices to a sub-pixel grid, so a centre
//! within [`UNSURE`] of an edge may fall on the other side there: [`candidates_at`]
//! lists what the GPU may show instead.

use glam::{DVec2, DVec3};

use super::ScreenVertex;

/// A pixel centre closer than this to an edge (in pixels) lies on it: the error of f64
/// on geometry that is exact, such as a quad's diagonal through pixel centres.
pub const ON_EDGE: f64 = 1e-8;

/// Closer than this, the GPU may see the centre on the other side of the edge: its f32
/// vertices, snapped to 1/256 of a pixel, can move the edge by about this much.
pub const UNSURE: f64 = 1.0 / 128.0;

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

/// GL requires only that exactly one of two triangles sharing an edge draws a pixel
/// centre on it (OpenGL 3.3 core, 3.6.1). Mesa's llvmpipe, like D3D-style hardware, uses
/// the top-left rule, applied in GL's window coordinates, whose y grows upwards; another
/// driver's choice is why a centre on an edge also lists the other side. A centre on a triangle's left edge
/// is drawn, one on its right edge is not, and one on a horizontal edge is drawn when
/// the triangle lies above the edge on screen (the rule's "top" is the lower y in GL's
/// window). tests/tests/probe_edges.rs checks this against the GPU. `inward` is the
/// edge's normal into the triangle, on the y-down screen.
pub fn fill_rule_draws(inward: DVec2) -> bool {
    let horizontal = inward.x.abs() <= 1e-9 * inward.length();
    match horizontal {
        true => inward.y < 0.0,
        false => inward.x > 0.0,
    }
}

/// The three edge functions of a triangle, unnormalized: `e[i] · (x, y, 1)` is zero on
/// the edge opposite vertex i, of the sign of the triangle's winding on its inner side.
fn edge_functions(v: [&ScreenVertex; 3]) -> [DVec3; 3] {
    let h = v.map(|v| v.homogeneous);
    [h[1].cross(h[2]), h[2].cross(h[0]), h[0].cross(h[1])]
}

/// Perspective-correct weights of the triangle's corners for the point of its plane seen
/// through window point `p`, inside the triangle or not (as for a quad's helper pixels).
pub fn perspective_weights(v: [&ScreenVertex; 3], p: DVec2) -> DVec3 {
    let e = edge_functions(v);
    let p = p.extend(1.0);
    let f = DVec3::new(e[0].dot(p), e[1].dot(p), e[2].dot(p));
    f / (f.x + f.y + f.z)
}

/// One triangle set up for coverage.
struct Setup {
    /// `edges[i] · (x, y, 1)` is ≥ 0 on the inner side of the edge opposite vertex i.
    edges: [DVec3; 3],
    /// 1 / |∇F|: an edge function times this is the distance in pixels.
    inverse_length: [f64; 3],
    /// The fill rule draws a centre on this edge.
    rule: [bool; 3],
    vertices: [ScreenVertex; 3],
}

/// A triangle's fragment at a pixel centre.
#[derive(Clone, Copy, Debug)]
struct Fragment {
    depth: f64,
    /// By the reference's arithmetic and the fill rule.
    drawn: bool,
    /// Which edges the centre is within [`UNSURE`] of.
    unsure: [bool; 3],
}

impl Fragment {
    fn is_sure(&self) -> bool {
        !self.unsure.contains(&true)
    }
}

impl Setup {
    /// `None` for a back-facing or degenerate triangle, one GL culls.
    fn new(v: [&ScreenVertex; 3]) -> Option<Setup> {
        let e = edge_functions(v);
        // The sign of the triangle's winding seen from the eye, also for a corner behind
        // it: a front face winds clockwise on the y-down screen, a negative determinant.
        let det = v[0].homogeneous.dot(e[0]);
        // (NaN too: a corner that is not a number draws nothing.)
        if det.is_nan() || det >= 0.0 {
            return None;
        }
        let edges = e.map(|e| -e);
        let gradient = |e: DVec3| DVec2::new(e.x, e.y);
        Some(Setup {
            edges,
            inverse_length: edges.map(|e| 1.0 / gradient(e).length()),
            rule: edges.map(|e| fill_rule_draws(gradient(e))),
            vertices: v.map(|v| *v),
        })
    }

    /// The centre's distance in pixels to each edge's line, positive inside.
    fn distances(&self, p: DVec2) -> [f64; 3] {
        let p = p.extend(1.0);
        std::array::from_fn(|i| {
            let f = self.edges[i].dot(p);
            match self.inverse_length[i].is_finite() {
                true => f * self.inverse_length[i],
                // An edge seen end on, through the eye: the whole screen is on one side.
                false if f >= 0.0 => f64::INFINITY,
                false => f64::NEG_INFINITY,
            }
        })
    }

    /// The fragment at window point `p`, if the triangle's part between the near and
    /// far planes is within [`UNSURE`] of it.
    fn fragment(&self, p: DVec2) -> Option<Fragment> {
        let d = self.distances(p);
        if d.iter().any(|&d| d.is_nan() || d < -UNSURE) {
            return None;
        }
        let drawn = (0..3).all(|i| d[i] > ON_EDGE || (d[i] >= -ON_EDGE && self.rule[i]));
        let p = p.extend(1.0);
        let f = DVec3::new(
            self.edges[0].dot(p),
            self.edges[1].dot(p),
            self.edges[2].dot(p),
        );
        let b = f / (f.x + f.y + f.z);
        let [a, c, e] = self.vertices;
        let w = b.dot(DVec3::new(
            a.homogeneous.z,
            c.homogeneous.z,
            e.homogeneous.z,
        ));
        let depth = b.dot(DVec3::new(a.clip_z, c.clip_z, e.clip_z)) / w;
        // The point behind the eye, or outside the near or far plane: clipped.
        (w > 0.0 && (-1.0..=1.0).contains(&depth)).then_some(Fragment {
            depth,
            drawn,
            unsure: d.map(|d| d <= UNSURE),
        })
    }

    /// The pixel rows and columns whose centres the triangle's part in front of the
    /// near plane may cover: its corners after clipping against z = −w.
    fn bounds(&self, width: u32, height: u32) -> Option<[i64; 4]> {
        let mut lo = DVec2::INFINITY;
        let mut hi = DVec2::NEG_INFINITY;
        let v = self.vertices;
        for k in 0..3 {
            let (a, b) = (v[k], v[(k + 1) % 3]);
            let (da, db) = (a.clip_z + a.homogeneous.z, b.clip_z + b.homogeneous.z);
            let mut corner = |h: DVec3| {
                let p = DVec2::new(h.x, h.y) / h.z;
                (lo, hi) = (lo.min(p), hi.max(p));
            };
            if da >= 0.0 {
                corner(a.homogeneous);
            }
            if (da >= 0.0) != (db >= 0.0) {
                let t = da / (da - db);
                corner(a.homogeneous.lerp(b.homogeneous, t));
            }
        }
        // The same centres as the exact test at the bounds' edges.
        let margin = UNSURE;
        let x0 = ((lo.x - 0.5 - margin).ceil()).max(0.0);
        let y0 = ((lo.y - 0.5 - margin).ceil()).max(0.0);
        let x1 = ((hi.x - 0.5 + margin).floor()).min(width as f64 - 1.0);
        let y1 = ((hi.y - 0.5 + margin).floor()).min(height as f64 - 1.0);
        let finite = [x0, y0, x1, y1].iter().all(|v| v.is_finite());
        (finite && x0 <= x1 && y0 <= y1).then(|| [x0, y0, x1, y1].map(|v| v as i64))
    }

    /// The edge opposite corner `i`, its corners in a fixed order: the same edge of two
    /// triangles gives the same key.
    fn edge_key(&self, i: usize) -> [u64; 8] {
        let corner = |v: &ScreenVertex| {
            let h = v.homogeneous;
            [h.x, h.y, h.z, v.clip_z].map(f64::to_bits)
        };
        let (a, b) = (
            corner(&self.vertices[(i + 1) % 3]),
            corner(&self.vertices[(i + 2) % 3]),
        );
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        [a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]]
    }
}

/// Whether fragment `a` of triangle `a.0` is the one seen over `b`'s, drawn in order
/// with the LEQUAL depth test.
fn in_front((a, a_depth): (usize, f64), (b, b_depth): (usize, f64)) -> bool {
    match a > b {
        true => a_depth <= b_depth,
        false => a_depth < b_depth,
    }
}

fn nearest(hit: Option<Hit>, triangle: usize, depth: f64) -> Option<Hit> {
    match hit {
        Some(h) if !in_front((triangle, depth), (h.triangle, h.depth)) => hit,
        _ => Some(Hit { triangle, depth }),
    }
}

/// What a pixel centre sees: the reference's answer, and what else the GPU may show.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidates {
    /// The visible triangle by the reference's arithmetic and the fill rule, as
    /// [`rasterize`] gives it.
    pub hit: Option<Hit>,
    /// What the GPU may show instead (`None`: the background), when the centre is within
    /// [`UNSURE`] of an edge that decides it.
    pub others: Vec<Option<Hit>>,
}

/// What the pixel centre `centre` sees among `triangles`, drawn in order.
pub fn candidates_at<'a>(
    triangles: impl Iterator<Item = [&'a ScreenVertex; 3]>,
    centre: DVec2,
) -> Candidates {
    let mut fragments = Vec::new();
    for (index, v) in triangles.enumerate() {
        if let Some(setup) = Setup::new(v) {
            if let Some(fragment) = setup.fragment(centre) {
                fragments.push((index, fragment, setup));
            }
        }
    }
    let (mut hit, mut sure) = (None, None);
    for (index, f, _) in &fragments {
        if f.drawn {
            hit = nearest(hit, *index, f.depth);
        }
        if f.is_sure() {
            sure = nearest(sure, *index, f.depth);
        }
    }
    // Any fragment near an edge that would be seen over the sure one, if drawn.
    let unsure: Vec<&(usize, Fragment, Setup)> = (fragments.iter())
        .filter(|(index, f, _)| {
            !f.is_sure() && sure.is_none_or(|s| in_front((*index, f.depth), (s.triangle, s.depth)))
        })
        .collect();
    let mut possible: Vec<Option<Hit>> = (unsure.iter())
        .map(|(triangle, f, _)| {
            Some(Hit {
                triangle: *triangle,
                depth: f.depth,
            })
        })
        .collect();
    // The sure one shows only if none of those is drawn; but of two triangles sharing
    // the edge, GL draws one.
    let edges_near = |(_, f, setup): &&(usize, Fragment, Setup)| {
        (0..3)
            .filter(|&i| f.unsure[i])
            .map(|i| setup.edge_key(i))
            .collect::<Vec<_>>()
    };
    let near: Vec<Vec<[u64; 8]>> = unsure.iter().map(edges_near).collect();
    let shared = (0..near.len())
        .any(|a| (a + 1..near.len()).any(|b| near[a].iter().any(|e| near[b].contains(e))));
    if !shared {
        possible.push(sure);
    }
    let others = (possible.into_iter())
        .filter(|p| p.map(|p| p.triangle) != hit.map(|h| h.triangle))
        .collect();
    Candidates { hit, others }
}

/// The triangle a pixel centre sees among `triangles` drawn in order, LEQUAL: what
/// [`rasterize`] gives at that pixel, without the rest of the frame.
pub fn hit_at<'a>(
    triangles: impl Iterator<Item = [&'a ScreenVertex; 3]>,
    centre: DVec2,
) -> Option<Hit> {
    let mut hit = None;
    for (index, v) in triangles.enumerate() {
        let fragment = Setup::new(v).and_then(|setup| setup.fragment(centre));
        if let Some(f) = fragment.filter(|f| f.drawn) {
            hit = nearest(hit, index, f.depth);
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
        let Some(setup) = Setup::new(t.map(|i| &vertices[i])) else {
            continue; // back-facing or degenerate
        };
        let Some([x0, y0, x1, y1]) = setup.bounds(width, height) else {
            continue; // behind the eye, or outside the view
        };
        for y in y0..=y1 {
            for x in x0..=x1 {
                let centre = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                let Some(f) = setup.fragment(centre).filter(|f| f.drawn) else {
                    continue;
                };
                let slot = &mut hits[(y as u32 * width + x as u32) as usize];
                *slot = nearest(*slot, index, f.depth);
            }
        }
    }
    Coverage {
        width,
        height,
        hits,
    }
}
