//! The abstract layout of a names-only room: how many things each receptacle holds, and
//! the surfaces that hold them.
//!
//! A receptacle holds its `capacity` when one is given (never more cells than the room
//! has objects). The others share what is left of a scene's [`MAX_SLOTS`] cells evenly,
//! each up to a square grid with a cell for every object — then any arrangement fits, as
//! in every room of up to 5,000 / N receptacles. In a larger home (1,000 things in 40
//! receptacles would need 40,000 cells, and the planner's tables are objects × cells),
//! each receptacle without a capacity holds 5,000 / M things: with N ≤ 1,000 objects
//! that is room for at least 4.5 times the objects in all, and in each receptacle for
//! 4.5 times its even share.
//!
//! A receptacle of c cells is one surface of `cols × (c / cols)` cells, `cols = ⌈√c⌉`,
//! plus a surface of the `c mod cols` cells left, in a row beside it: exactly c cells,
//! as compact as a square (semantic coherence counts distances within a receptacle).

use super::validate::MAX_SLOTS;

/// How many things each receptacle holds, from the capacities given (`None`: not given)
/// and the room's number of objects; `Err` says what is wrong, of the receptacles as a
/// whole.
pub fn capacities(n_objects: usize, given: &[Option<usize>]) -> Result<Vec<usize>, String> {
    let n = n_objects.max(1);
    let side = (n as f64).sqrt().ceil() as usize;
    let square = side * side;
    let stated: usize = given.iter().flatten().map(|&c| c.min(n)).sum();
    if stated > MAX_SLOTS {
        return Err(format!(
            "the capacities given add up to {stated} places (counting at most one per object \
             for each receptacle); a room has at most {MAX_SLOTS}"
        ));
    }
    let open = given.iter().filter(|c| c.is_none()).count();
    let share = (MAX_SLOTS - stated)
        .checked_div(open)
        .map_or(0, |per| square.min(per));
    if open > 0 && share == 0 {
        return Err(format!(
            "the capacities given take all of a room's {MAX_SLOTS} places, and {open} \
             receptacle(s) have none: give them a capacity too, or smaller ones elsewhere"
        ));
    }
    let cells: Vec<usize> = given
        .iter()
        .map(|c| c.map_or(share, |c| c.min(n)))
        .collect();
    let total: usize = cells.iter().sum();
    if total < n_objects {
        return Err(format!(
            "the receptacles hold {total} things in all, fewer than the room's {n_objects} \
             objects: give larger capacities"
        ));
    }
    Ok(cells)
}

/// One abstract surface: its centre's x and y offsets from the receptacle's, its extent
/// and its grid, in cells of `pitch`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Block {
    pub center: [f64; 2],
    pub extent: [f64; 2],
    pub slots: [usize; 2],
}

/// The surfaces of a receptacle of `cells` cells (see the module's notes), centred on
/// the receptacle's middle, and the receptacle's width along x.
pub fn blocks(cells: usize, pitch: f64) -> (Vec<Block>, f64) {
    let cells = cells.max(1);
    let cols = (cells as f64).sqrt().ceil() as usize;
    let rows = cells / cols;
    let rest = cells % cols;
    let height = (rows + usize::from(rest > 0)) as f64 * pitch;
    let width = cols as f64 * pitch;
    let mut out = Vec::with_capacity(2);
    if rows > 0 {
        out.push(Block {
            center: [0.0, -height / 2.0 + rows as f64 * pitch / 2.0],
            extent: [width, rows as f64 * pitch],
            slots: [cols, rows],
        });
    }
    if rest > 0 {
        let w = rest as f64 * pitch;
        out.push(Block {
            center: [-width / 2.0 + w / 2.0, height / 2.0 - pitch / 2.0],
            extent: [w, pitch],
            slots: [rest, 1],
        });
    }
    (out, width)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_small_room_has_a_square_for_every_object_in_every_receptacle() {
        // 13 objects: a 4 × 4 square each, as before capacities existed.
        assert_eq!(capacities(13, &[None, None, None]), Ok(vec![16, 16, 16]));
        let (b, w) = blocks(16, 0.3);
        assert_eq!(b.len(), 1);
        assert_eq!(b[0].slots, [4, 4]);
        assert!((w - 1.2).abs() < 1e-12);
        assert!(b[0].center[1].abs() < 1e-12);
    }

    #[test]
    fn a_whole_home_shares_the_cells_and_still_holds_everything() {
        let c = capacities(1000, &vec![None; 40]).expect("fits");
        assert_eq!(c, vec![125; 40]);
        assert!(c.iter().sum::<usize>() <= MAX_SLOTS);
        // The largest room: 1,000 objects in 500 receptacles, 10 each.
        let c = capacities(1000, &vec![None; 500]).expect("fits");
        assert_eq!(c[0], 10);
        assert!(c.iter().sum::<usize>() >= 1000);
    }

    #[test]
    fn given_capacities_are_exact_and_the_rest_share_what_is_left() {
        let c = capacities(1000, &[Some(3), None, Some(2000)]).expect("fits");
        // 2000 is more than there are objects: 1,000 cells do.
        assert_eq!(c[0], 3);
        assert_eq!(c[2], 1000);
        // the square of 1,000 objects is 32 × 32 = 1,024 ≤ 5,000 − 1,003.
        assert_eq!(c[1], 1024);
        for cells in [1usize, 2, 3, 7, 10, 125, 1000] {
            let (b, _) = blocks(cells, 0.3);
            let n: usize = b.iter().map(|b| b.slots[0] * b.slots[1]).sum();
            assert_eq!(n, cells, "{cells} cells");
        }
    }

    #[test]
    fn capacities_that_cannot_work_are_refused_with_the_reason() {
        let e = capacities(10, &[Some(2), Some(3)]).expect_err("5 < 10");
        assert!(
            e.contains("hold 5 things in all") && e.contains("10 objects"),
            "{e}"
        );
        let e = capacities(1000, &[Some(1000); 6]).expect_err("6,000 places");
        assert!(e.contains("6000") && e.contains("5000"), "{e}");
        let e = capacities(
            1000,
            &[
                Some(1000),
                Some(1000),
                Some(1000),
                Some(1000),
                Some(1000),
                None,
            ],
        )
        .expect_err("none left");
        assert!(e.contains("1 receptacle(s) have none"), "{e}");
    }

    #[test]
    fn the_two_surfaces_of_a_receptacle_do_not_overlap() {
        let (b, w) = blocks(7, 0.3);
        // 3 columns: a 3 × 2 grid and one cell beside it, in a row above.
        assert_eq!(b.len(), 2);
        assert_eq!((b[0].slots, b[1].slots), ([3, 2], [1, 1]));
        let top_of_first = b[0].center[1] + b[0].extent[1] / 2.0;
        let bottom_of_second = b[1].center[1] - b[1].extent[1] / 2.0;
        assert!((top_of_first - bottom_of_second).abs() < 1e-12);
        assert!(b[1].center[0] - b[1].extent[0] / 2.0 >= -w / 2.0 - 1e-12);
    }
}
