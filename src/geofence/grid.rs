//! A uniform grid over the zone parts' bounding boxes: the tracker's candidate query (issue 17,
//! item 2: "zone checks that scale with what is near").
//!
//! Why not the R-tree for that query: a member's tracker refills its candidate cache about every
//! second path segment, and with 10 000 small zones along the flights' corridor rstar's
//! `locate_in_envelope_intersecting` visited ≈ 18 nodes per query, pushing each one's children
//! on its iterator's stack: ≈ 3 300 instructions per query, 0.24 M of the member's 1.42 M
//! (callgrind, standard profile on the real GFS file). Here a query reads the few cells under
//! its box, each a contiguous run of (box, part) records, and tests the boxes in place. The
//! R-tree stays for the point queries (landings, footprint tests), which are few.
//!
//! Each box is stored in every cell it overlaps, and reported only from the first cell (the
//! lowest column and row) that both it and the query overlap, so each is reported once and no
//! per-query bookkeeping is needed. A box that would fill more than [`WIDE_CELLS`] cells (a
//! large zone in a file of small ones) goes to a short list tested at every query instead.

/// A part's box and its index, as stored in a cell.
#[derive(Clone, Copy, Debug)]
struct Item {
    min: [f64; 2],
    max: [f64; 2],
    /// The first column and row of cells the box overlaps.
    first_cell: [u32; 2],
    part: u32,
}

/// Boxes per cell where they are spread evenly (the cell's area is this many times the area per
/// box). Fewer, larger cells hold each box in fewer cells but test more per query; the corridor
/// bench's instructions per member (callgrind) were 1.313 M at 1, 1.287 M at 4, 1.286 M at 9
/// (before `cell` lost its `floor`: 1.278 M at 4 now).
const CELL_BOXES: f64 = 4.0;
/// Most cells a box may take before it goes to the always-tested list.
const WIDE_CELLS: usize = 64;
/// Most columns or rows of cells.
const MAX_SIDE: usize = 1024;

/// The grid: cells of `size` degrees from `origin`, `nx` × `ny` of them, row-major, each the
/// items `items[start[c]..start[c + 1]]`.
#[derive(Debug)]
pub(super) struct BoxGrid {
    origin: [f64; 2],
    size: [f64; 2],
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<Item>,
    wide: Vec<Item>,
}

impl BoxGrid {
    /// The grid of `boxes` (min, max corners, lon/lat degrees; box `i` is reported as `i`). A
    /// cell holds about [`CELL_BOXES`] boxes where they are spread evenly.
    pub(super) fn new(boxes: &[([f64; 2], [f64; 2])]) -> BoxGrid {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for (min, max) in boxes {
            for d in 0..2 {
                lo[d] = lo[d].min(min[d]);
                hi[d] = hi[d].max(max[d]);
            }
        }
        let mut grid = BoxGrid {
            origin: [0.0; 2],
            size: [1.0; 2],
            nx: 1,
            ny: 1,
            start: vec![0, 0],
            items: Vec::new(),
            wide: Vec::new(),
        };
        if !(lo[0].is_finite() && lo[1].is_finite() && hi[0].is_finite() && hi[1].is_finite()) {
            // No boxes (or none finite): every query reports nothing, or the wide list.
            grid.wide = boxes
                .iter()
                .enumerate()
                .map(|(i, (min, max))| Item {
                    min: *min,
                    max: *max,
                    first_cell: [0, 0],
                    part: i as u32,
                })
                .collect();
            return grid;
        }
        let extent = [(hi[0] - lo[0]).max(1e-9), (hi[1] - lo[1]).max(1e-9)];
        let side = CELL_BOXES.sqrt() * (extent[0] * extent[1] / boxes.len() as f64).sqrt();
        let cells = |e: f64| ((e / side).ceil() as usize).clamp(1, MAX_SIDE);
        grid.nx = cells(extent[0]);
        grid.ny = cells(extent[1]);
        grid.origin = lo;
        grid.size = [extent[0] / grid.nx as f64, extent[1] / grid.ny as f64];
        // Two passes: count per cell, then place (compressed rows).
        let mut count = vec![0u32; grid.nx * grid.ny + 1];
        let mut placed = Vec::with_capacity(boxes.len());
        for (i, (min, max)) in boxes.iter().enumerate() {
            let [x0, y0] = grid.cell(*min);
            let [x1, y1] = grid.cell(*max);
            let item = Item {
                min: *min,
                max: *max,
                first_cell: [x0 as u32, y0 as u32],
                part: i as u32,
            };
            if (x1 - x0 + 1) * (y1 - y0 + 1) > WIDE_CELLS {
                grid.wide.push(item);
                continue;
            }
            for y in y0..=y1 {
                for x in x0..=x1 {
                    count[y * grid.nx + x + 1] += 1;
                }
            }
            placed.push((item, [x0, y0, x1, y1]));
        }
        for c in 1..count.len() {
            count[c] += count[c - 1];
        }
        let mut next = count.clone();
        let empty = Item {
            min: [0.0; 2],
            max: [0.0; 2],
            first_cell: [0, 0],
            part: 0,
        };
        grid.items = vec![empty; count.last().copied().unwrap_or(0) as usize];
        for (item, [x0, y0, x1, y1]) in placed {
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let slot = &mut next[y * grid.nx + x];
                    grid.items[*slot as usize] = item;
                    *slot += 1;
                }
            }
        }
        grid.start = count;
        grid
    }

    /// The cell (column, row) of a point, clamped to the grid (NaN to cell 0). The cast
    /// truncates, which is the floor for the non-negative values it is given (`floor` itself is
    /// a libm call on baseline x86-64).
    #[inline]
    fn cell(&self, p: [f64; 2]) -> [usize; 2] {
        let at = |d: usize, n: usize| {
            let c = (p[d] - self.origin[d]) / self.size[d];
            (c.max(0.0) as usize).min(n - 1)
        };
        [at(0, self.nx), at(1, self.ny)]
    }

    /// Calls `found` with the index, min and max corners of every box that meets the closed box
    /// `min..max` (touching counts, as for rstar's `locate_in_envelope_intersecting`), each
    /// once, in no particular order.
    #[inline]
    pub(super) fn for_each_meeting(
        &self,
        min: [f64; 2],
        max: [f64; 2],
        mut found: impl FnMut(u32, [f64; 2], [f64; 2]),
    ) {
        let meets = |it: &Item| {
            it.min[0] <= max[0] && it.min[1] <= max[1] && it.max[0] >= min[0] && it.max[1] >= min[1]
        };
        for it in &self.wide {
            if meets(it) {
                found(it.part, it.min, it.max);
            }
        }
        if self.items.is_empty() {
            return;
        }
        let [x0, y0] = self.cell(min);
        let [x1, y1] = self.cell(max);
        for y in y0..=y1 {
            for x in x0..=x1 {
                let c = y * self.nx + x;
                let (Some(&a), Some(&b)) = (self.start.get(c), self.start.get(c + 1)) else {
                    continue;
                };
                for it in self.items.get(a as usize..b as usize).unwrap_or(&[]) {
                    // Reported from the first cell both overlap: the box's first column and
                    // row, or the query's where the box starts before it.
                    if meets(it)
                        && x as u32 == it.first_cell[0].max(x0 as u32)
                        && y as u32 == it.first_cell[1].max(y0 as u32)
                    {
                        found(it.part, it.min, it.max);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::ChaCha8Rng;
    use rand::{RngExt, SeedableRng};

    /// Every box meeting the query, by brute force.
    fn brute(boxes: &[([f64; 2], [f64; 2])], min: [f64; 2], max: [f64; 2]) -> Vec<usize> {
        (0..boxes.len())
            .filter(|&i| {
                let (a, b) = boxes[i];
                a[0] <= max[0] && a[1] <= max[1] && b[0] >= min[0] && b[1] >= min[1]
            })
            .collect()
    }

    /// What the grid of `boxes` reports for the query, sorted; each box with its own corners.
    fn query(
        g: &BoxGrid,
        boxes: &[([f64; 2], [f64; 2])],
        min: [f64; 2],
        max: [f64; 2],
    ) -> Vec<usize> {
        let mut v = Vec::new();
        g.for_each_meeting(min, max, |i, lo, hi| {
            let i = i as usize;
            assert_eq!((lo, hi), boxes[i], "box {i} reported with other corners");
            v.push(i);
        });
        v.sort_unstable();
        v
    }

    #[test]
    fn reports_every_meeting_box_once() {
        // A pseudo-random mix: many small boxes, a few long thin ones, one huge (the wide
        // list), boxes sharing edges and corners with the queries.
        let mut rng = ChaCha8Rng::seed_from_u64(12345);
        let mut r = || rng.random::<f64>();
        let mut boxes = Vec::new();
        for _ in 0..2000 {
            let (x, y) = (-78.0 + 3.0 * r(), 39.0 + 2.0 * r());
            let (w, h) = (0.03 * r(), 0.03 * r());
            boxes.push(([x, y], [x + w, y + h]));
        }
        for k in 0..5 {
            let y = 39.0 + 0.4 * k as f64;
            boxes.push(([-78.0, y], [-75.0, y + 0.001]));
        }
        boxes.push(([-80.0, 37.0], [-70.0, 45.0]));
        boxes.push(([-77.0, 40.0], [-77.0, 40.0]));
        let g = BoxGrid::new(&boxes);
        assert!(!g.wide.is_empty() && g.nx > 10 && g.ny > 10);
        for _ in 0..3000 {
            let (x, y) = (-78.5 + 4.0 * r(), 38.5 + 3.0 * r());
            let (w, h) = (0.2 * r() * r(), 0.2 * r() * r());
            let (min, max) = ([x, y], [x + w, y + h]);
            assert_eq!(
                query(&g, &boxes, min, max),
                brute(&boxes, min, max),
                "query {min:?}..{max:?}"
            );
        }
        // Touching counts: the degenerate box and a query whose corner is a box's corner.
        let (a, b) = boxes[0];
        assert!(query(&g, &boxes, b, [b[0] + 1e-3, b[1] + 1e-3]).contains(&0));
        assert!(query(&g, &boxes, [a[0] - 1e-3, a[1] - 1e-3], a).contains(&0));
        assert!(query(&g, &boxes, [-77.0, 40.0], [-77.0, 40.0]).contains(&(boxes.len() - 1)));
        // Outside the grid and NaN: only what truly meets.
        assert_eq!(
            query(&g, &boxes, [10.0, 10.0], [11.0, 11.0]),
            Vec::<usize>::new()
        );
        assert_eq!(
            query(&g, &boxes, [f64::NAN; 2], [f64::NAN; 2]),
            Vec::<usize>::new()
        );
    }

    /// Points on a 4 × 4 lattice, 1° apart: the grid is 2 × 2 cells of 1.5°, and the lattice's
    /// north-east point lies exactly on the grid's far edges, in the last cell (not one past it).
    #[test]
    fn boxes_on_the_far_edges_are_in_the_last_cells() {
        let boxes: Vec<([f64; 2], [f64; 2])> = (0..16)
            .map(|k| {
                let p = [f64::from(k % 4), f64::from(k / 4)];
                (p, p)
            })
            .collect();
        let g = BoxGrid::new(&boxes);
        assert_eq!((g.nx, g.ny), (2, 2));
        assert_eq!(g.cell([3.0, 3.0]), [1, 1]);
        assert_eq!(g.cell([1.5, 0.0]), [1, 0]);
        assert_eq!(g.cell([-1.0, 7.0]), [0, 1]);
        for (k, (p, _)) in boxes.iter().enumerate() {
            assert_eq!(query(&g, &boxes, *p, *p), vec![k]);
        }
        assert_eq!(query(&g, &boxes, [0.5, 0.5], [3.0, 3.0]).len(), 9);
    }

    #[test]
    fn empty_and_single_box_grids() {
        let boxes = [];
        let g = BoxGrid::new(&boxes);
        assert!(query(&g, &boxes, [-180.0, -90.0], [180.0, 90.0]).is_empty());
        let boxes = [([1.0, 2.0], [1.0, 2.0])];
        let g = BoxGrid::new(&boxes);
        assert_eq!(query(&g, &boxes, [0.0, 0.0], [5.0, 5.0]), vec![0]);
        assert_eq!(
            query(&g, &boxes, [1.5, 0.0], [5.0, 5.0]),
            Vec::<usize>::new()
        );
    }
}
