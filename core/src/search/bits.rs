//! Bit tricks of the hot loops: counting and walking the bits of a move
//! mask, and a cell's column and row without a division.

use crate::model::airspace::CellId;

/// The number of bits set in a move mask. `u32::count_ones` is one
/// instruction only where the target has POPCNT, which the default x86-64
/// target does not assume (it is a dozen there); the masks of 8 moves are
/// one byte, looked up.
#[inline(always)]
pub(super) fn ones(mask: u32) -> u64 {
    const BYTE: [u8; 256] = {
        let mut t = [0; 256];
        let mut i = 0;
        while i < 256 {
            t[i] = (i as u32).count_ones() as u8;
            i += 1;
        }
        t
    };
    if mask < 256 {
        BYTE[mask as usize] as u64
    } else {
        mask.count_ones() as u64
    }
}

/// The set bits of a mask of moves, lowest first.
#[inline]
pub(super) fn bits(mut mask: u32) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (mask != 0).then(|| {
            let dir = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            dir
        })
    })
}

/// A cell's column and row by a multiplication instead of a division
/// (Lemire, Kaser and Kurz, "Faster remainder by direct computation": with
/// `m = floor(2^64 / cols) + 1`, `id / cols` is the high 64 bits of `m *
/// id` for every 32-bit `id`); the search does this once per expansion.
#[derive(Clone, Copy, Debug)]
pub(super) struct ColRow {
    cols: u32,
    /// `floor(2^64 / cols) + 1`, or 0 for one column.
    m: u64,
}

impl ColRow {
    pub(super) fn new(cols: u32) -> ColRow {
        let m = if cols > 1 {
            u64::MAX / cols as u64 + 1
        } else {
            0
        };
        ColRow { cols, m }
    }

    #[inline]
    pub(super) fn of(&self, id: CellId) -> (u32, u32) {
        if self.cols == 1 {
            return (0, id);
        }
        let row = ((self.m as u128 * id as u128) >> 64) as u32;
        (id - row * self.cols, row)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ones_counts_the_bits_of_any_mask() {
        for m in (0..1u32 << 16).chain([u32::MAX, 1 << 31, 0x8000_00ff, 0x0f0f_0f0f]) {
            assert_eq!(ones(m), m.count_ones() as u64, "{m:#x}");
        }
    }

    #[test]
    fn column_and_row_by_multiplication_match_the_division() {
        let mut x: u64 = 0x853c_49e6_748f_ea9b;
        let mut rand = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x as u32
        };
        for cols in [
            1,
            2,
            3,
            7,
            30,
            64,
            481,
            512,
            1000,
            4096,
            65_535,
            1 << 20,
            u32::MAX,
        ] {
            let cr = ColRow::new(cols);
            let edges = [0, 1, cols - 1, cols, u32::MAX - 1, u32::MAX];
            for id in edges.into_iter().chain((0..10_000).map(|_| rand())) {
                assert_eq!(cr.of(id), (id % cols, id / cols), "{id} / {cols}");
            }
        }
    }
}
