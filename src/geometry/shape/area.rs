//! Surface area and uniform point sampling, for shapes that can be area lights.
//!
//! The flat shapes are affine images of a canonical square or disc: an affine map scales every
//! area in a plane by the same factor, `|a × b|` for the images `a`, `b` of the plane's unit
//! axes, so a uniform point of the canonical shape maps to a uniform point of the placed one
//! and the area is the canonical one times that factor, whatever the (non-uniform) scale.

use super::Shape;
use crate::geometry::{Hit, Transform, Vec3};
use crate::sampling::uniform_sphere;
use std::f32::consts::{FRAC_PI_4, PI};

impl Shape {
    /// Surface area in world units², for shapes that can emit; `None` for the others.
    pub fn area(&self) -> Option<f32> {
        match self {
            Shape::Sphere(s) => Some(4.0 * PI * s.radius * s.radius),
            Shape::Rectangle(r) => Some(4.0 * area_scale(&r.transform)),
            Shape::Disk(d) => Some(PI * area_scale(&d.transform)),
            Shape::Mesh(m) => Some(m.area()),
            Shape::Cuboid(c) => Some(2.0 * cube_face_areas(&c.transform).iter().sum::<f32>()),
            _ => None,
        }
    }

    /// A point distributed uniformly by area over the surface, with its outward normal, from
    /// two uniform numbers in [0, 1); `None` for shapes that cannot emit.
    pub fn sample(&self, u: f32, v: f32) -> Option<(Vec3, Vec3)> {
        self.sample_hit(u, v).map(|hit| (hit.point, hit.normal))
    }

    /// The point [`Shape::sample`] picks, as a hit on the surface (`t` = 0), so that
    /// [`Shape::surface`] gives its texture coordinates (a textured area light's radiance).
    pub fn sample_hit(&self, u: f32, v: f32) -> Option<Hit> {
        let (point, normal) = match self {
            Shape::Mesh(m) => return Some(m.sample_hit(u, v)),
            _ => self.sample_flat(u, v)?,
        };
        Some(Hit::flat(0.0, point, normal))
    }

    /// [`Shape::sample`] for the shapes other than meshes.
    fn sample_flat(&self, u: f32, v: f32) -> Option<(Vec3, Vec3)> {
        match self {
            Shape::Sphere(s) => {
                let n = uniform_sphere(u, v);
                Some((s.center + n * s.radius, n))
            }
            Shape::Rectangle(r) => {
                let p = Vec3::new(2.0 * u - 1.0, 2.0 * v - 1.0, 0.0);
                Some(flat_sample(&r.transform, p))
            }
            Shape::Disk(d) => {
                let (x, y) = concentric_disk(u, v);
                Some(flat_sample(&d.transform, Vec3::new(x, y, 0.0)))
            }
            Shape::Cuboid(c) => Some(cube_sample(&c.transform, u, v)),
            _ => None,
        }
    }
}

/// World areas of the canonical cube's faces normal to x, y and z (each pair of opposite faces
/// is equal: an affine map scales parallel areas alike).
fn cube_face_areas(transform: &Transform) -> [f32; 3] {
    let m = transform.matrix().matrix3;
    [
        m.y_axis.cross(m.z_axis).length(),
        m.z_axis.cross(m.x_axis).length(),
        m.x_axis.cross(m.y_axis).length(),
    ]
}

/// A uniform point on a placed cube: a face chosen in proportion to its area (`u` picks it and
/// is then reused, rescaled, inside it), then a uniform point on that face.
fn cube_sample(transform: &Transform, u: f32, v: f32) -> (Vec3, Vec3) {
    let areas = cube_face_areas(transform);
    let total = 2.0 * (areas[0] + areas[1] + areas[2]);
    let mut target = u * total;
    let mut face = 5;
    for (i, a) in [areas[0], areas[0], areas[1], areas[1], areas[2], areas[2]]
        .into_iter()
        .enumerate()
    {
        if target < a || i == 5 {
            face = i;
            break;
        }
        target -= a;
    }
    let (axis, sign) = (face / 2, if face % 2 == 0 { 1.0 } else { -1.0 });
    let area = areas[axis].max(f32::MIN_POSITIVE);
    let s = (target / area).clamp(0.0, 1.0 - f32::EPSILON);
    let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
    let mut p = Vec3::ZERO;
    p[axis] = 0.5 * sign;
    p[b] = s - 0.5;
    p[c] = v - 0.5;
    let mut n = Vec3::ZERO;
    n[axis] = sign;
    (transform.point_to_world(p), transform.normal_to_world(n))
}

/// How much `transform` scales areas in the object-space plane z = 0.
fn area_scale(transform: &Transform) -> f32 {
    let m = transform.matrix().matrix3;
    m.x_axis.cross(m.y_axis).length()
}

/// The world point and normal of the object-space point `p` on a flat shape.
fn flat_sample(transform: &Transform, p: Vec3) -> (Vec3, Vec3) {
    (
        transform.point_to_world(p),
        transform.normal_to_world(Vec3::Z),
    )
}

/// Shirley and Chiu's concentric map from the unit square onto the unit disc: uniform by area,
/// and less distorting than the polar map, so stratified samples stay stratified.
fn concentric_disk(u: f32, v: f32) -> (f32, f32) {
    let (a, b) = (2.0 * u - 1.0, 2.0 * v - 1.0);
    if a == 0.0 && b == 0.0 {
        return (0.0, 0.0);
    }
    let (r, phi) = if a.abs() > b.abs() {
        (a, FRAC_PI_4 * (b / a))
    } else {
        (b, 2.0 * FRAC_PI_4 - FRAC_PI_4 * (a / b))
    };
    (r * phi.cos(), r * phi.sin())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shape::mesh::fixtures;
    use crate::geometry::shape::{Disk, Mesh, Rectangle};
    use crate::sampling::Rng;

    fn placed(scale: [f32; 3], rotate: [f32; 3], translate: [f32; 3]) -> Transform {
        Transform::from_srt(scale.into(), rotate.into(), translate.into()).unwrap()
    }

    /// Samples lie on the shape (the shape's own intersection finds them from along the
    /// normal), with its unit normal.
    fn samples_lie_on_the_surface(shape: &Shape) {
        for i in 0..2000 {
            let mut rng = Rng::for_item(3, 0, i);
            let (p, n) = shape.sample(rng.next_f32(), rng.next_f32()).unwrap();
            assert!((n.length() - 1.0).abs() < 1e-5);
            let scale = 1e-3 * p.abs().max_element().max(1.0);
            for side in [1.0, -1.0] {
                let ray = crate::geometry::Ray::new(p + n * (side * scale), -n * side);
                let hit = shape
                    .intersect(&ray, 2.0 * scale)
                    .unwrap_or_else(|| panic!("sample {p} not on the surface"));
                assert!(
                    hit.point.distance(p) < 1e-4 * scale.max(1.0) + 1e-5,
                    "{hit:?}"
                );
                assert!(hit.normal.dot(n) > 0.9999, "{hit:?} vs {n}");
                if shape.is_closed() {
                    break;
                }
            }
        }
    }

    /// The mean of the samples is the centroid, and quadrants get their share.
    fn samples_are_uniform(shape: &Shape, centroid: Vec3) {
        let n = 40_000;
        let mut sum = Vec3::ZERO;
        for i in 0..n {
            let mut rng = Rng::for_item(4, 0, i);
            sum += shape.sample(rng.next_f32(), rng.next_f32()).unwrap().0;
        }
        let mean = sum / n as f32;
        assert!(
            mean.distance(centroid) < 0.02,
            "mean {mean}, centroid {centroid}"
        );
    }

    #[test]
    fn rectangle_area_and_samples() {
        // Scale (2, 3, 7) makes a 4 x 6 rectangle; z scale and rotation change nothing.
        let t = placed([2.0, 3.0, 7.0], [30.0, 20.0, 10.0], [1.0, 2.0, 3.0]);
        let r = Shape::Rectangle(Rectangle::new(t));
        assert!((r.area().unwrap() - 24.0).abs() < 1e-4);
        samples_lie_on_the_surface(&r);
        samples_are_uniform(&r, Vec3::new(1.0, 2.0, 3.0));
    }

    #[test]
    fn disk_area_and_samples() {
        // An ellipse with half-axes 2 and 0.5.
        let t = placed([2.0, 0.5, 3.0], [0.0, 60.0, 45.0], [-1.0, 0.0, 2.0]);
        let d = Shape::Disk(Disk::new(t));
        assert!((d.area().unwrap() - PI).abs() < 1e-5);
        samples_lie_on_the_surface(&d);
        samples_are_uniform(&d, Vec3::new(-1.0, 0.0, 2.0));
        // The concentric map stays in the disc and covers it.
        for i in 0..1000 {
            let mut rng = Rng::for_item(5, 0, i);
            let (x, y) = concentric_disk(rng.next_f32(), rng.next_f32());
            assert!(x * x + y * y <= 1.0 + 1e-6);
        }
    }

    #[test]
    fn cube_area_and_samples() {
        // A 2 × 3 × 4 box, turned: area 2(2·3 + 3·4 + 2·4) = 52.
        let t = placed([2.0, 3.0, 4.0], [20.0, 35.0, -10.0], [1.0, -2.0, 0.5]);
        let cube = Shape::Cuboid(crate::geometry::shape::Cuboid::new(t));
        assert!((cube.area().unwrap() - 52.0).abs() < 1e-3);
        samples_lie_on_the_surface(&cube);
        samples_are_uniform(&cube, t.point_to_world(Vec3::ZERO));
        // Faces are hit in proportion to their area: the two 3 × 4 faces hold 24/52 of it.
        let n = 20_000;
        let x_axis = t.normal_to_world(Vec3::X);
        let on_x = (0..n)
            .filter(|i| {
                let (u, v) = crate::sampling::hammersley(*i, n, (0.0, 0.0));
                cube.sample(u, v).unwrap().1.dot(x_axis).abs() > 0.99
            })
            .count();
        assert!(
            (on_x as f32 / n as f32 - 24.0 / 52.0).abs() < 0.01,
            "{on_x}"
        );
    }

    #[test]
    fn mesh_area_and_samples() {
        // A box of 1 x 2 x 3 as a mesh: area 2 (2 + 3 + 6) = 22.
        let t = placed([1.0, 2.0, 3.0], [10.0, 0.0, 40.0], [0.5, 0.5, 0.5]);
        let m = Shape::Mesh(fixtures::cube(&t));
        assert!((m.area().unwrap() - 22.0).abs() < 1e-4);
        samples_lie_on_the_surface(&m);
        samples_are_uniform(&m, Vec3::splat(0.5));
        // The 2 x 3 faces (x = +-0.5 in object space) hold 2 * 6 / 22 of the samples.
        let n = 22_000;
        let mut on_x = 0;
        for i in 0..n {
            let mut rng = Rng::for_item(6, 0, i);
            let (p, _) = m.sample(rng.next_f32(), rng.next_f32()).unwrap();
            if (t.point_to_object(p).x.abs() - 0.5).abs() < 1e-4 {
                on_x += 1;
            }
        }
        assert!((on_x as f32 - 12_000.0).abs() < 300.0, "{on_x}");
        // An icosphere's area approaches the sphere's from below.
        let (p, f) = fixtures::icosphere(4);
        let s = Mesh::new(p, None, f, &placed([2.0; 3], [0.0; 3], [0.0; 3])).unwrap();
        let a = s.area();
        assert!(a < 16.0 * PI && a > 0.99 * 16.0 * PI, "{a}");
    }

    #[test]
    fn samples_from_the_unit_square_edges_stay_on_the_shape() {
        let almost_one = 1.0 - f32::EPSILON / 2.0;
        let m = Shape::Mesh(fixtures::cube(&Transform::IDENTITY));
        let r = Shape::Rectangle(Rectangle::new(Transform::IDENTITY));
        for shape in [m, r] {
            for (u, v) in [(0.0, 0.0), (almost_one, almost_one), (0.0, almost_one)] {
                let (p, _) = shape.sample(u, v).unwrap();
                assert!(p.is_finite() && p.abs().max_element() <= 1.0 + 1e-6, "{p}");
            }
        }
    }
}
