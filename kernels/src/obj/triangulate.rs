//! Polygons into triangles: a fan for the convex polygons that nearly
//! every file holds, and ear clipping for the others, which a fan fills wrongly (an L
//! or a star drawn over its own notches).

use glam::{Vec2, Vec3};

/// The most corners ear clipping is tried on (it takes time that grows as the cube
/// of the corners); a larger polygon is fanned.
pub const MOST_CLIPPED_CORNERS: usize = 512;

/// Appends the triangles of a polygon with corners at `corners` (in order) to `out`, as
/// indices into `corners`, each turning the way the polygon turns.
pub fn triangulate(corners: &[Vec3], out: &mut Vec<[u32; 3]>) {
    let n = corners.len();
    if n < 3 {
        return;
    }
    if n == 3 || n > MOST_CLIPPED_CORNERS || is_convex(corners) {
        out.extend((1..n as u32 - 1).map(|k| [0, k, k + 1]));
        return;
    }
    ear_clip(&project(corners), out);
}

/// The polygon's normal by Newell's method: right for any planar polygon, convex or
/// not, and a fair average for a warped one.
fn newell_normal(corners: &[Vec3]) -> Vec3 {
    let mut normal = Vec3::ZERO;
    for (i, a) in corners.iter().enumerate() {
        let b = corners[(i + 1) % corners.len()];
        normal += Vec3::new(
            (a.y - b.y) * (a.z + b.z),
            (a.z - b.z) * (a.x + b.x),
            (a.x - b.x) * (a.y + b.y),
        );
    }
    normal
}

/// Whether every corner turns the same way about the polygon's normal (straight
/// corners count as either): then a fan covers it exactly.
fn is_convex(corners: &[Vec3]) -> bool {
    let normal = newell_normal(corners);
    let n = corners.len();
    (0..n).all(|i| {
        let (a, b, c) = (corners[i], corners[(i + 1) % n], corners[(i + 2) % n]);
        (b - a).cross(c - b).dot(normal) >= 0.0
    })
}

/// The corners in the plane that the normal is most nearly perpendicular to, turned
/// so that the polygon runs anticlockwise there.
fn project(corners: &[Vec3]) -> Vec<Vec2> {
    let normal = newell_normal(corners);
    let a = normal.abs();
    let (axis, sign) = if a.x >= a.y && a.x >= a.z {
        (0, normal.x)
    } else if a.y >= a.z {
        (1, normal.y)
    } else {
        (2, normal.z)
    };
    corners
        .iter()
        .map(|p| {
            let (u, v) = match axis {
                0 => (p.y, p.z),
                1 => (p.z, p.x),
                _ => (p.x, p.y),
            };
            if sign < 0.0 {
                Vec2::new(v, u)
            } else {
                Vec2::new(u, v)
            }
        })
        .collect()
}

fn cross(o: Vec2, a: Vec2, b: Vec2) -> f32 {
    (a - o).perp_dot(b - o)
}

/// Ear clipping of an anticlockwise polygon: cut off, again and again, a convex corner
/// whose triangle holds no other corner. A polygon with no such corner left (one that
/// crosses itself) has its rest fanned.
fn ear_clip(points: &[Vec2], out: &mut Vec<[u32; 3]>) {
    let mut left: Vec<u32> = (0..points.len() as u32).collect();
    let at = |i: u32| points[i as usize];
    while left.len() > 3 {
        let m = left.len();
        let ear = (0..m).find(|&k| {
            let (a, b, c) = (left[(k + m - 1) % m], left[k], left[(k + 1) % m]);
            let (pa, pb, pc) = (at(a), at(b), at(c));
            if cross(pa, pb, pc) <= 0.0 {
                return false; // a reflex or straight corner
            }
            !left.iter().any(|&o| {
                let p = at(o);
                o != a
                    && o != b
                    && o != c
                    && p != pa
                    && p != pb
                    && p != pc
                    && cross(pa, pb, p) >= 0.0
                    && cross(pb, pc, p) >= 0.0
                    && cross(pc, pa, p) >= 0.0
            })
        });
        match ear {
            Some(k) => {
                out.push([left[(k + m - 1) % m], left[k], left[(k + 1) % m]]);
                left.remove(k);
            }
            None => break,
        }
    }
    out.extend((1..left.len() - 1).map(|k| [left[0], left[k], left[k + 1]]));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(corners: &[Vec3], triangles: &[[u32; 3]]) -> f32 {
        let p = |i: u32| corners[i as usize];
        triangles
            .iter()
            .map(|t| (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0])).z * 0.5)
            .sum()
    }

    #[test]
    fn convex_polygons_are_fanned_as_tobj_fans_them() {
        let square = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let mut out = Vec::new();
        triangulate(&square, &mut out);
        assert_eq!(out, [[0, 1, 2], [0, 2, 3]]);
    }

    #[test]
    fn an_l_and_a_star_are_covered_exactly_with_their_winding() {
        // An L of area 3, its notch at the fan's first corner, both windings.
        let l: Vec<Vec3> = [(1, 1), (1, 2), (0, 2), (0, 0), (2, 0), (2, 1)]
            .map(|(x, y)| Vec3::new(x as f32, y as f32, 0.0))
            .to_vec();
        for corners in [l.clone(), l.iter().rev().copied().collect()] {
            let mut out = Vec::new();
            triangulate(&corners, &mut out);
            assert_eq!(out.len(), 4);
            let polygon = newell_normal(&corners).z * 0.5;
            assert!((area(&corners, &out) - polygon).abs() < 1e-5, "{out:?}");
            assert!((polygon.abs() - 3.0).abs() < 1e-5);
            for t in &out {
                assert_eq!(area(&corners, &[*t]).signum(), polygon.signum(), "{out:?}");
            }
        }
        // A five-pointed star in the XZ plane.
        let star: Vec<Vec3> = (0..10)
            .map(|i| {
                let r = if i % 2 == 0 { 1.0 } else { 0.4 };
                let a = i as f32 * std::f32::consts::PI / 5.0;
                Vec3::new(r * a.cos(), 0.0, r * a.sin())
            })
            .collect();
        let mut out = Vec::new();
        triangulate(&star, &mut out);
        assert_eq!(out.len(), 8);
        let normal = newell_normal(&star);
        for t in &out {
            let p = |k: usize| star[t[k] as usize];
            assert!((p(1) - p(0)).cross(p(2) - p(0)).dot(normal) > 0.0, "{t:?}");
        }
    }
}
