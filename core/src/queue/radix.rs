//! The radix heap.
//!
//! Keys are non-negative `f64`s, whose bit patterns order as the numbers
//! do. Each key has an image, `q`: by default a coarse one, its bits
//! without the lowest 40 of the mantissa (the key to 1 part in 4096), and
//! for exact keys ([`RadixHeap::set_exact`]) all its bits; exact keys may
//! also be whole numbers, such as costs in quanta ([`RadixHeap::push_bits`]). Items live in
//! buckets by the highest 6-bit digit in which `q` differs from the last
//! image taken out, and by the value of that digit: bucket `(level,
//! digit)` holds the keys that agree with the last image above digit
//! `level` and have `digit` there, and bucket 0 the keys whose image equals
//! it. Every key of a bucket is below every key of a bucket that comes
//! later in (level, digit) order, so the least key is in the first
//! non-empty bucket; taking it out empties that bucket into lower levels.
//! An item moves at most once per level (4 levels for 24-bit images, 11
//! for whole keys) and mostly once or twice: pushes are O(1) and pops
//! amortised O(levels).
//!
//! The image matters for speed. Sums of move costs that are equal but for
//! rounding differ in their last bits, and a radix heap on the bits
//! themselves would take every such variant out with a redistribution of
//! its own: the coarse image puts them in one bucket. Where the keys are
//! exact (sums of move lengths that are multiples of one power of two, see
//! [`crate::rules::MoveTable`]), equal costs have equal bits, and the bits
//! themselves are the best image: bucket 0 then holds one key only and
//! needs no sorting, which is faster than coarse images and a sort.
//!
//! The order is exact: bucket 0 is kept sorted by the keys themselves
//! (sorted when a redistribution fills it, and pushes of keys not above its
//! least go on top), so keys that share an image still come out in order.
//! A key pushed into bucket 0 above its least needs an insertion in the
//! middle: while bucket 0 is short it is one (a small move of memory), and
//! beyond that the key goes to a binary heap beside bucket 0 (O(log n)), a
//! pop taking the lesser of the two tops; so no push costs more than a
//! logarithm, even with thousands of keys of one image.
//! Among equal keys the last pushed mostly comes out first, which among
//! states of equal F favours the one found last (usually the deepest).

use super::{Late, sort_descending};

/// The low bits of a key that its coarse image drops (see the module's
/// documentation).
const COARSE_SHIFT: u32 = 40;

/// Bits of an exact key's image (all), of a digit, and levels of buckets.
const IMAGE_BITS: u32 = 64;
const DIGIT_BITS: u32 = 6;
const DIGITS: usize = 1 << DIGIT_BITS;
const LEVELS: usize = IMAGE_BITS.div_ceil(DIGIT_BITS) as usize;

/// The longest bucket 0 that a push inserts into; beyond it, pushes above
/// its least key go to the late heap.
const SHORT: usize = 32;

/// A radix heap of `(key, item)`.
#[derive(Clone, Debug)]
pub struct RadixHeap<T> {
    /// `(key bits, item)`: bucket 0, then `(level, digit)` at `1 + level *
    /// DIGITS + digit`. Bucket 0 is sorted by key, descending (least last).
    buckets: Vec<Vec<(u64, T)>>,
    /// Bit `level` set when a bucket of that level is not empty.
    levels: u32,
    /// Bit `digit` of `digits[level]` set when that bucket is not empty.
    digits: [u64; LEVELS],
    /// Keys of bucket 0's image pushed above its least key.
    late: std::collections::BinaryHeap<Late<T>>,
    /// Pushes into `late` so far, for its order among equal keys.
    seq: u64,
    /// The image of the last key taken out.
    last: u64,
    /// The key bits an image drops: [`COARSE_SHIFT`], or 0 for exact keys.
    shift: u32,
    len: usize,
}

impl<T: Copy> Default for RadixHeap<T> {
    fn default() -> Self {
        RadixHeap::new()
    }
}

impl<T: Copy> RadixHeap<T> {
    pub fn new() -> RadixHeap<T> {
        RadixHeap {
            buckets: (0..1 + LEVELS * DIGITS).map(|_| Vec::new()).collect(),
            levels: 0,
            digits: [0; LEVELS],
            late: std::collections::BinaryHeap::new(),
            seq: 0,
            last: 0,
            shift: COARSE_SHIFT,
            len: 0,
        }
    }

    /// Whether the keys are exact: equal costs have equal bits (sums
    /// without rounding). They are then their own images, and bucket 0
    /// needs no sorting. Only on an empty heap.
    pub fn set_exact(&mut self, exact: bool) {
        debug_assert!(self.is_empty(), "the images of the keys in it would change");
        self.shift = if exact { 0 } else { COARSE_SHIFT };
    }

    /// The image of a key's bits.
    #[inline]
    fn image(&self, bits: u64) -> u64 {
        bits >> self.shift
    }

    /// The bucket of an image, and its level and digit (0, 0 for bucket 0).
    #[inline]
    fn bucket(&self, q: u64) -> (usize, usize, usize) {
        let x = q ^ self.last;
        if x == 0 {
            return (0, 0, 0);
        }
        let level = ((63 - x.leading_zeros()) / DIGIT_BITS) as usize;
        let digit = (q >> (level as u32 * DIGIT_BITS)) as usize & (DIGITS - 1);
        (1 + level * DIGITS + digit, level, digit)
    }

    /// Puts an item in a bucket other than 0, marking it not empty.
    #[inline]
    fn put(&mut self, b: (usize, usize, usize), k: u64, item: T) {
        self.buckets[b.0].push((k, item));
        self.levels |= 1 << b.1;
        self.digits[b.1] |= 1 << b.2;
    }

    /// Empties the heap, keeping its memory.
    pub fn clear(&mut self) {
        for b in &mut self.buckets {
            b.clear();
        }
        self.levels = 0;
        self.digits = [0; LEVELS];
        self.late.clear();
        self.seq = 0;
        self.last = 0;
        self.len = 0;
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Adds an item. A key whose image is below the last one taken out
    /// (which a consistent heuristic only produces by a rounding error of
    /// an ulp or so) goes with bucket 0's, in order.
    #[inline(always)]
    pub fn push(&mut self, key: f64, item: T) {
        self.push_bits(key.max(0.0).to_bits(), item);
    }

    /// Adds an item by the bits of its key: those of a non-negative `f64`,
    /// or, in an exact heap ([`RadixHeap::set_exact`]), any whole number
    /// that orders as the keys do (costs in quanta, say). One heap's keys
    /// are all of one kind between two [`RadixHeap::clear`]s.
    #[inline(always)]
    pub fn push_bits(&mut self, k: u64, item: T) {
        let b = self.bucket(self.image(k).max(self.last));
        if b.0 == 0 {
            match self.buckets[0].last() {
                Some(&(top, _)) if k > top => self.push_above(k, item),
                _ => self.buckets[0].push((k, item)),
            }
        } else {
            self.put(b, k, item);
        }
        self.len += 1;
    }

    /// Puts a key of bucket 0's image that is above bucket 0's least: into
    /// its place in bucket 0 while that is short (a small move of memory),
    /// else into the late heap.
    #[inline(never)]
    fn push_above(&mut self, k: u64, item: T) {
        let b0 = &mut self.buckets[0];
        if b0.len() <= SHORT {
            let at = b0.partition_point(|&(x, _)| x >= k);
            b0.insert(at, (k, item));
        } else {
            self.late.push(Late {
                key: k,
                seq: self.seq,
                item,
            });
            self.seq += 1;
        }
    }

    /// Takes out an item with the least key: `(key, item)`.
    #[inline]
    pub fn pop(&mut self) -> Option<(f64, T)> {
        self.pop_bits().map(|(k, item)| (f64::from_bits(k), item))
    }

    /// [`RadixHeap::pop`], with the key's bits as pushed
    /// ([`RadixHeap::push_bits`]).
    #[inline]
    pub fn pop_bits(&mut self) -> Option<(u64, T)> {
        if self.len == 0 {
            return None;
        }
        if self.buckets[0].is_empty() && self.late.is_empty() {
            self.redistribute();
        }
        self.len -= 1;
        // On a tie the late item: most of bucket 0 came from the
        // redistribution, before it.
        let late_first = match (self.buckets[0].last(), self.late.peek()) {
            (Some(&(k, _)), Some(l)) => l.key <= k,
            (None, _) => true,
            (Some(_), None) => false,
        };
        let (k, item) = if late_first {
            let l = self.late.pop().expect("not empty");
            (l.key, l.item)
        } else {
            self.buckets[0].pop().expect("not empty")
        };
        Some((k, item))
    }

    /// Empties the first non-empty bucket into lower ones, the least image
    /// in it becoming the last one taken out (so that it lands in bucket 0,
    /// which is empty before and sorted after).
    fn redistribute(&mut self) {
        let level = self.levels.trailing_zeros() as usize;
        debug_assert!(level < LEVELS, "a non-empty heap has a bucket");
        let digit = self.digits[level].trailing_zeros() as usize;
        let i = 1 + level * DIGITS + digit;
        let mut items = std::mem::take(&mut self.buckets[i]);
        self.digits[level] &= !(1 << digit);
        if self.digits[level] == 0 {
            self.levels &= !(1 << level);
        }
        // The image is monotone in the key: the least key has the least.
        self.last = self.image(items.iter().map(|x| x.0).min().expect("not empty"));
        for &(k, item) in &items {
            let b = self.bucket(self.image(k));
            if b.0 == 0 {
                self.buckets[0].push((k, item));
            } else {
                self.put(b, k, item);
            }
        }
        // Least key last; the sort is stable, so among equal keys the last
        // pushed stays on top. Exact keys in bucket 0 are all one key.
        if self.shift == 0 {
            debug_assert!(self.buckets[0].iter().all(|x| x.0 == self.buckets[0][0].0));
        } else {
            sort_descending(&mut self.buckets[0]);
        }
        // Keep the emptied bucket's memory for later.
        items.clear();
        self.buckets[i] = items;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pops_in_key_order_with_monotone_pushes() {
        let mut h = RadixHeap::new();
        let mut x: u64 = 12345;
        let mut rand = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x % 1000) as f64 / 7.0
        };
        for i in 0..200 {
            h.push(rand(), i);
        }
        let mut last = 0.0;
        let mut popped = Vec::new();
        let mut next = 200;
        while let Some((k, item)) = h.pop() {
            assert!(k >= last, "{k} after {last}");
            last = k;
            popped.push(item);
            // Push keys at or above the last popped, as A* does.
            if next < 700 {
                h.push(last + rand(), next);
                next += 1;
            }
        }
        // Every item pushed came out, once.
        popped.sort();
        assert_eq!(popped, (0..700).collect::<Vec<_>>());
        assert!(h.is_empty());
    }

    /// Pushes and pops keys with steps from ulps to a million (keys that
    /// share an image, and keys many digits apart), checking that every
    /// pop is in order; the keys in the order taken out.
    fn pops_over_many_levels(exact: bool) -> Vec<u64> {
        let mut x: u64 = 0x2545_f491_4f6c_dd1d;
        let mut rand = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let mut h = RadixHeap::new();
        h.set_exact(exact);
        let mut last = 0.0f64;
        let mut out = Vec::new();
        let mut take = |h: &mut RadixHeap<u32>, last: &mut f64| {
            let (k, _) = h.pop().expect("not empty");
            assert!(k >= *last, "{k} after {last} (exact: {exact})");
            *last = k;
            out.push(k.to_bits());
        };
        let mut pushed = 0;
        for round in 0..20_000u32 {
            let r = rand();
            let step = match r % 4 {
                0 => 0.0,
                1 => f64::from_bits(last.to_bits() + r % 1000) - last,
                2 => (r % 1000) as f64 * 1e-3,
                _ => (r % 1000) as f64 * 10f64.powi((r >> 10) as i32 % 7),
            };
            h.push(last + step, round);
            pushed += 1;
            if rand() % 3 != 0 {
                take(&mut h, &mut last);
            }
        }
        while !h.is_empty() {
            take(&mut h, &mut last);
        }
        assert_eq!(out.len(), pushed);
        out
    }

    #[test]
    fn pops_in_key_order_over_many_levels_and_near_ties() {
        pops_over_many_levels(false);
    }

    #[test]
    fn exact_images_give_the_same_order_as_coarse_ones() {
        // Exactness only makes the images finer: any keys still come out
        // in order, the same keys in the same order.
        assert_eq!(pops_over_many_levels(true), pops_over_many_levels(false));
    }

    #[test]
    fn exact_keys_of_one_value_come_out_last_in_first_out() {
        // Multiples of a power of two, as the planner's plain F are: ties
        // are equal bits, and bucket 0 holds one key at a time.
        let q = 2f64.powi(-20);
        let mut h = RadixHeap::new();
        h.set_exact(true);
        for (i, k) in [5, 3, 5, 3, 9, 5].into_iter().enumerate() {
            h.push(k as f64 * q, i);
        }
        let mut out = Vec::new();
        while let Some((k, i)) = h.pop() {
            out.push(((k / q) as u32, i));
        }
        assert_eq!(out, [(3, 3), (3, 1), (5, 5), (5, 2), (5, 0), (9, 4)]);
    }

    #[test]
    fn keys_closer_than_the_fixed_point_step_come_out_in_order() {
        // 2^-30 apart: they share an image, and both the pushes
        // into bucket 0 and the redistributions must order them.
        let step = (2.0f64).powi(-30);
        let mut h = RadixHeap::new();
        let order = [7u32, 3, 9, 0, 5, 1, 8, 2, 6, 4];
        for &i in &order {
            h.push(10.0 + i as f64 * step, i);
        }
        assert_eq!(h.pop(), Some((10.0, 0)));
        // Pushes at and above the last key taken out, into bucket 0.
        h.push(10.0 + 4.5 * step, 45);
        h.push(10.0 + 0.5 * step, 5_0);
        let got: Vec<u32> = std::iter::from_fn(|| h.pop().map(|x| x.1)).collect();
        assert_eq!(got, vec![50, 1, 2, 3, 4, 45, 5, 6, 7, 8, 9]);
    }

    #[test]
    fn many_keys_of_one_image_pushed_out_of_order_come_out_in_order() {
        let mut h = RadixHeap::new();
        h.push(1000.0, u32::MAX);
        assert_eq!(h.pop(), Some((1000.0, u32::MAX)));
        // 500 keys within 1e-3 of each other (one image), in a scrambled
        // order: past the first few, bucket 0 is long and the late heap
        // takes those above its least.
        let keys: Vec<u32> = (0..500u32).map(|i| i * 277 % 500).collect();
        for &i in &keys {
            h.push(1000.0 + i as f64 * 2e-6, i);
        }
        let got: Vec<u32> = std::iter::from_fn(|| h.pop().map(|x| x.1)).collect();
        assert_eq!(got, (0..500).collect::<Vec<_>>());
    }

    #[test]
    fn equal_keys_come_out_last_in_first_out_and_low_keys_first() {
        let mut h = RadixHeap::new();
        h.push(2.0, 'a');
        h.push(2.0, 'b');
        h.push(5.0, 'c');
        assert_eq!(h.pop(), Some((2.0, 'b')));
        h.push(1.0, 'd'); // below the last key: next out, with its own key
        h.push(2.0, 'e');
        assert_eq!(h.pop(), Some((1.0, 'd')));
        assert_eq!(h.pop(), Some((2.0, 'e')));
        assert_eq!(h.pop(), Some((2.0, 'a')));
        assert_eq!(h.pop(), Some((5.0, 'c')));
        assert_eq!(h.pop(), None);
    }
}
