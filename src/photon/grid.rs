//! A hashed uniform grid over one pass's photons, for the fixed-radius queries of progressive
//! photon mapping.
//!
//! Every query of a pass asks for the photons within the same radius `r`, so the grid's cells
//! are cubes of side `2r`: the ball of radius `r` around any point overlaps at most two cells
//! along each axis, eight in all. Cells are hashed into a table of about twice as many slots as
//! there are photons (Teschner et al. 2003's hash of the cell's integer coordinates), and the
//! photons are sorted by slot with one counting sort, so a slot's photons are one contiguous
//! run: the build is two linear passes and one allocation per array, a query reads at most
//! eight runs. Different cells that share a slot only cost a few extra distance tests; two of a
//! query's own cells that share a slot are read once.
//!
//! `benches/photon_grid.rs` measures it against a fixed-radius query of the kd-tree
//! ([`crate::photon::map::PhotonMap`]): see BENCHMARKS.md.

use super::Photon;
use crate::color::Rgb;
use crate::geometry::Vec3;

/// Photons hashed into cells of side twice the query radius.
#[derive(Clone, Debug, Default)]
pub struct PhotonGrid {
    /// Photon positions in slot order.
    positions: Vec<Vec3>,
    /// Photon directions (unit, travelling into the surface) in slot order.
    directions: Vec<Vec3>,
    /// Photon powers in slot order.
    powers: Vec<Rgb>,
    /// Path segments from the light, in slot order.
    segments: Vec<u8>,
    /// `starts[s]..starts[s + 1]` are slot `s`'s photons.
    starts: Vec<u32>,
    /// Side of a cell: twice the radius.
    cell: f32,
    /// `1 / cell`.
    inverse_cell: f32,
    /// The query radius.
    radius: f32,
}

/// Teschner et al.'s spatial hash of integer cell coordinates.
#[inline]
fn hash(x: i32, y: i32, z: i32) -> u32 {
    (x as u32).wrapping_mul(73_856_093)
        ^ (y as u32).wrapping_mul(19_349_663)
        ^ (z as u32).wrapping_mul(83_492_791)
}

impl PhotonGrid {
    /// The grid over `photons`, whose paths had `segments[i]` segments each, for queries of
    /// `radius` (> 0).
    pub fn build(photons: &[Photon], segments: &[u8], radius: f32) -> Self {
        assert_eq!(
            photons.len(),
            segments.len(),
            "one segment count per photon"
        );
        let cell = 2.0 * radius;
        let inverse_cell = 1.0 / cell;
        let slots = (2 * photons.len()).next_power_of_two().max(16);
        let mask = (slots - 1) as u32;
        let slot_of = |p: Vec3| {
            let c = (p * inverse_cell).floor();
            (hash(c.x as i32, c.y as i32, c.z as i32) & mask) as usize
        };
        let slot: Vec<u32> = photons.iter().map(|p| slot_of(p.position) as u32).collect();
        let mut starts = vec![0u32; slots + 1];
        for &s in &slot {
            starts[s as usize + 1] += 1;
        }
        for i in 0..slots {
            starts[i + 1] += starts[i];
        }
        let mut next: Vec<u32> = starts[..slots].to_vec();
        let mut order = vec![0u32; photons.len()];
        for (i, &s) in slot.iter().enumerate() {
            order[next[s as usize] as usize] = i as u32;
            next[s as usize] += 1;
        }
        let positions = order
            .iter()
            .map(|&i| photons[i as usize].position)
            .collect();
        let directions = order
            .iter()
            .map(|&i| photons[i as usize].direction)
            .collect();
        let powers = order.iter().map(|&i| photons[i as usize].power).collect();
        let segments = order.iter().map(|&i| segments[i as usize]).collect();
        Self {
            positions,
            directions,
            powers,
            segments,
            starts,
            cell,
            inverse_cell,
            radius,
        }
    }

    /// The query radius.
    pub fn radius(&self) -> f32 {
        self.radius
    }

    /// Photons held.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether the grid holds no photon.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Heap bytes the grid holds.
    pub fn heap_bytes(&self) -> usize {
        self.positions.capacity() * std::mem::size_of::<Vec3>() * 2
            + self.powers.capacity() * std::mem::size_of::<Rgb>()
            + self.starts.capacity() * 4
            + self.segments.capacity()
    }

    /// Calls `visit(direction, power, distance²)` for every photon within the radius of
    /// `point` whose path had at most `max_segments` segments, each once.
    #[inline]
    pub fn for_each_within(
        &self,
        point: Vec3,
        max_segments: u32,
        mut visit: impl FnMut(Vec3, Rgb, f32),
    ) {
        if self.positions.is_empty() {
            return;
        }
        let r2 = self.radius * self.radius;
        let mask = (self.starts.len() - 2) as u32;
        // The two cells along each axis the ball may reach: the point's own and its nearer
        // neighbour.
        let scaled = point * self.inverse_cell;
        let base = scaled.floor();
        let frac = scaled - base;
        let step = |f: f32| if f < 0.5 { -1 } else { 1 };
        let (bx, by, bz) = (base.x as i32, base.y as i32, base.z as i32);
        let (sx, sy, sz) = (step(frac.x), step(frac.y), step(frac.z));
        let mut seen = [u32::MAX; 8];
        let mut n_seen = 0;
        for dz in [0, sz] {
            for dy in [0, sy] {
                for dx in [0, sx] {
                    let slot = hash(bx + dx, by + dy, bz + dz) & mask;
                    if seen[..n_seen].contains(&slot) {
                        continue;
                    }
                    seen[n_seen] = slot;
                    n_seen += 1;
                    let (start, end) = (
                        self.starts[slot as usize] as usize,
                        self.starts[slot as usize + 1] as usize,
                    );
                    for i in start..end {
                        let d2 = (self.positions[i] - point).length_squared();
                        if d2 < r2 && u32::from(self.segments[i]) <= max_segments {
                            visit(self.directions[i], self.powers[i], d2);
                        }
                    }
                }
            }
        }
        debug_assert!(self.cell > 0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    fn random_photons(n: usize, seed: u64, spread: f32) -> Vec<Photon> {
        let mut rng = Rng::for_item(seed, 90, 0);
        (0..n)
            .map(|i| Photon {
                position: Vec3::new(
                    (rng.next_f32() - 0.5) * spread,
                    (rng.next_f32() - 0.5) * spread * 0.1,
                    (rng.next_f32() - 0.5) * spread,
                ),
                direction: -Vec3::Y,
                power: Rgb::splat(i as f32),
            })
            .collect()
    }

    #[test]
    fn finds_exactly_the_photons_within_the_radius() {
        for (n, radius, spread) in [(1, 0.3, 1.0), (2000, 0.05, 1.0), (5000, 0.2, 3.0)] {
            let photons = random_photons(n, n as u64, spread);
            let grid = PhotonGrid::build(&photons, &vec![2; photons.len()], radius);
            let mut rng = Rng::for_item(1, 91, n as u64);
            for _ in 0..300 {
                let q = Vec3::new(
                    (rng.next_f32() - 0.5) * spread * 1.2,
                    (rng.next_f32() - 0.5) * spread * 0.12,
                    (rng.next_f32() - 0.5) * spread * 1.2,
                );
                let mut found: Vec<u32> = Vec::new();
                grid.for_each_within(q, u32::MAX, |_, power, d2| {
                    assert!(d2 < radius * radius);
                    found.push(power.x as u32);
                });
                found.sort_unstable();
                let mut want: Vec<u32> = photons
                    .iter()
                    .filter(|p| (p.position - q).length_squared() < radius * radius)
                    .map(|p| p.power.x as u32)
                    .collect();
                want.sort_unstable();
                assert_eq!(found, want, "n {n}, r {radius}, query {q}");
            }
        }
    }

    #[test]
    fn negative_coordinates_and_cell_boundaries_are_handled() {
        let radius = 0.5;
        // Photons straddling cell boundaries at multiples of 1.0 (the cell side), on both
        // sides of zero.
        let photons: Vec<Photon> = [-1.01f32, -0.99, -0.01, 0.01, 0.99, 1.01]
            .iter()
            .enumerate()
            .map(|(i, &x)| Photon {
                position: Vec3::new(x, 0.0, 0.0),
                direction: -Vec3::Y,
                power: Rgb::splat(i as f32),
            })
            .collect();
        let segments: Vec<u8> = (0..photons.len() as u8).collect();
        let grid = PhotonGrid::build(&photons, &segments, radius);
        for q in [-1.0f32, -0.5, 0.0, 0.5, 1.0] {
            let mut count = 0;
            grid.for_each_within(Vec3::new(q, 0.0, 0.0), 3, |_, _, _| count += 1);
            let want = photons
                .iter()
                .zip(&segments)
                .filter(|(p, s)| (p.position.x - q).abs() < radius && **s <= 3)
                .count();
            assert_eq!(count, want, "query {q}");
        }
    }
}
