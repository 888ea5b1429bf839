//! A hashed uniform grid over one pass's light vertices, for merging: cells of twice the
//! radius, so that the ball around a query point lies in the 2 × 2 × 2 cells nearest to it
//! (SmallVCM's layout). The grid holds indices in a fixed order, so a query visits its
//! vertices in the same order whatever thread built or asks it.

use crate::geometry::Vec3;

/// Light vertex indices bucketed by cell.
pub struct VertexGrid {
    /// The low corner the cells are counted from.
    origin: Vec3,
    /// One over the cell size.
    inverse_cell: f32,
    radius2: f32,
    /// `starts[b]..starts[b + 1]` are bucket `b`'s entries in `entries`.
    starts: Vec<u32>,
    entries: Vec<u32>,
}

impl VertexGrid {
    /// The grid of `points` for queries of radius `radius`.
    pub fn build(points: &[Vec3], radius: f32) -> Self {
        let mut origin = Vec3::splat(f32::INFINITY);
        for p in points {
            origin = origin.min(*p);
        }
        if !origin.is_finite() {
            origin = Vec3::ZERO;
        }
        let cell = (2.0 * radius).max(f32::MIN_POSITIVE);
        let inverse_cell = 1.0 / cell;
        let buckets = points.len().next_power_of_two().max(1);
        let mut grid = Self {
            origin,
            inverse_cell,
            radius2: radius * radius,
            starts: vec![0; buckets + 1],
            entries: vec![0; points.len()],
        };
        let bucket_of: Vec<u32> = points
            .iter()
            .map(|p| grid.bucket(grid.cell_of(*p)) as u32)
            .collect();
        for &b in &bucket_of {
            grid.starts[b as usize + 1] += 1;
        }
        for b in 0..buckets {
            grid.starts[b + 1] += grid.starts[b];
        }
        let mut fill = grid.starts.clone();
        for (i, &b) in bucket_of.iter().enumerate() {
            grid.entries[fill[b as usize] as usize] = i as u32;
            fill[b as usize] += 1;
        }
        grid
    }

    /// The integer cell of `p`.
    #[inline]
    fn cell_of(&self, p: Vec3) -> [i64; 3] {
        let q = (p - self.origin) * self.inverse_cell;
        [q.x.floor() as i64, q.y.floor() as i64, q.z.floor() as i64]
    }

    /// The bucket of a cell.
    #[inline]
    fn bucket(&self, [x, y, z]: [i64; 3]) -> usize {
        let h = (x.wrapping_mul(73_856_093)
            ^ y.wrapping_mul(19_349_663)
            ^ z.wrapping_mul(83_492_791)) as u64;
        (h as usize) & (self.starts.len() - 2)
    }

    /// Calls `visit(index, distance²)` for every point within the radius of `p`, given the
    /// points the grid was built of; each point at most once.
    #[inline]
    pub fn for_each_within(&self, points: &[Vec3], p: Vec3, mut visit: impl FnMut(usize, f32)) {
        if self.entries.is_empty() {
            return;
        }
        // The 2 × 2 × 2 cells whose shared corner is nearest to p.
        let q = (p - self.origin) * self.inverse_cell - Vec3::splat(0.5);
        let base = [q.x.floor() as i64, q.y.floor() as i64, q.z.floor() as i64];
        let mut seen = [usize::MAX; 8];
        let mut count = 0;
        for dz in 0..2 {
            for dy in 0..2 {
                for dx in 0..2 {
                    let b = self.bucket([base[0] + dx, base[1] + dy, base[2] + dz]);
                    // Two cells may share a bucket: visit it once.
                    if seen[..count].contains(&b) {
                        continue;
                    }
                    seen[count] = b;
                    count += 1;
                    let range = self.starts[b] as usize..self.starts[b + 1] as usize;
                    for &i in &self.entries[range] {
                        let d2 = (points[i as usize] - p).length_squared();
                        if d2 <= self.radius2 {
                            visit(i as usize, d2);
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    #[test]
    fn a_query_finds_exactly_the_points_within_its_radius() {
        let mut rng = Rng::for_item(1, 2, 3);
        let points: Vec<Vec3> = (0..2000)
            .map(|_| Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32() * 0.1))
            .collect();
        let radius = 0.07;
        let grid = VertexGrid::build(&points, radius);
        for k in 0..50 {
            let p = Vec3::new(rng.next_f32(), rng.next_f32(), 0.05);
            let mut found = Vec::new();
            grid.for_each_within(&points, p, |i, _| found.push(i));
            found.sort_unstable();
            let expected: Vec<usize> = (0..points.len())
                .filter(|&i| (points[i] - p).length_squared() <= radius * radius)
                .collect();
            assert_eq!(found, expected, "query {k}");
        }
    }
}
