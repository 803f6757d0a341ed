//! The open list: a radix heap, a priority queue for keys that never go
//! below the last one taken out, which is what A* with a consistent
//! heuristic (and Dijkstra's algorithm) produce; and, for whole-number
//! keys that also stay within a known span above it, Dial's buckets on a
//! ring ([`DialQueue`], after the radix heap below).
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
//! needs no sorting. On the Moving AI maps that is 5-18 % faster than
//! coarse images and a sort.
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

/// The low bits of a key that its coarse image drops (see the module's
/// documentation).
const COARSE_SHIFT: u32 = 40;

/// Sorts items by key, descending, stably. Bucket 0 after a
/// redistribution is mostly a few items, often in order already: an
/// insertion sort does those without the general sort's setup.
#[inline]
fn sort_descending<T: Copy>(items: &mut [(u64, T)]) {
    if items.len() > 16 {
        items.sort_by_key(|x| std::cmp::Reverse(x.0));
        return;
    }
    for i in 1..items.len() {
        let x = items[i];
        let mut j = i;
        while j > 0 && items[j - 1].0 < x.0 {
            items[j] = items[j - 1];
            j -= 1;
        }
        items[j] = x;
    }
}

/// Bits of an exact key's image (all), of a digit, and levels of buckets.
const IMAGE_BITS: u32 = 64;
const DIGIT_BITS: u32 = 6;
const DIGITS: usize = 1 << DIGIT_BITS;
const LEVELS: usize = IMAGE_BITS.div_ceil(DIGIT_BITS) as usize;

/// The longest bucket 0 that a push inserts into; beyond it, pushes above
/// its least key go to the late heap.
const SHORT: usize = 32;

/// An item in a binary heap beside the buckets (a radix heap's, pushed
/// into bucket 0 above its least key; a [`DialQueue`]'s, beyond its ring):
/// least key first and, among equal keys, the greatest `seq` (the last
/// pushed, for a `seq` that counts pushes).
#[derive(Clone, Copy, Debug)]
struct Late<T> {
    key: u64,
    seq: u64,
    item: T,
}

impl<T> PartialEq for Late<T> {
    fn eq(&self, other: &Self) -> bool {
        (self.key, self.seq) == (other.key, other.seq)
    }
}

impl<T> Eq for Late<T> {}

impl<T> PartialOrd for Late<T> {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl<T> Ord for Late<T> {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        // `BinaryHeap` takes out the greatest: the least key, the latest.
        other.key.cmp(&self.key).then(self.seq.cmp(&other.seq))
    }
}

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

/// A bucket queue for exact whole-number keys that, once the least key is
/// taken out, all lie within a known span above it: Dial's buckets
/// (Dial, "Algorithm 360", 1969) on a ring, each bucket `2^shift` keys
/// wide. A* with a consistent heuristic has such keys: a key pushed while
/// the least key taken out is `f` is at most `f + 2c` for the dearest move
/// `c`, and never below `f`. Beside the radix heap ([`RadixHeap`]) it
/// needs no redistributions: an item is put in its bucket once, and taken
/// from it once.
///
/// The current bucket, the one of the least key, is sorted by key when it
/// becomes current (descending, stably: least key last and, among equal
/// keys, the last pushed), and pushes into it keep it so. A key beyond the
/// ring waits in a binary heap until the ring reaches it (so do the first
/// keys after [`DialQueue::clear`]: the ring starts at the least of them,
/// when the first is taken out), and a key below the current bucket joins
/// it, in order. The order is exact for any keys, among equal keys the
/// last pushed first; it is fast where keys stay within the span above the
/// least taken out, as a consistent heuristic's do. (The ring never moves
/// to a key pushed: moved to the first key of a search, whose later keys
/// can be lower, it would put them all into the current bucket, one
/// insertion each.)
#[derive(Clone, Debug)]
pub struct DialQueue<T> {
    /// The ring: bucket `b & mask` holds the keys `k` with `k >> shift ==
    /// b`, for `b` from `current` to `current + mask`.
    buckets: Vec<Vec<(u64, T)>>,
    /// Bit `i` set when bucket `i` (not the current one) is not empty.
    full: Vec<u64>,
    shift: u32,
    mask: u64,
    /// The current bucket number (`key >> shift`).
    current: u64,
    /// Keys beyond the ring, least first.
    far: std::collections::BinaryHeap<Late<T>>,
    seq: u64,
    len: usize,
}

impl<T: Copy> Default for DialQueue<T> {
    fn default() -> Self {
        DialQueue::new()
    }
}

impl<T: Copy> DialQueue<T> {
    /// An empty queue of one bucket (see [`DialQueue::set_span`]).
    pub fn new() -> DialQueue<T> {
        DialQueue {
            buckets: vec![Vec::new()],
            full: vec![0],
            shift: 0,
            mask: 0,
            current: 0,
            far: std::collections::BinaryHeap::new(),
            seq: 0,
            len: 0,
        }
    }

    /// Sets the buckets for keys that lie within `span` above the least
    /// key taken out, in buckets `width` wide or narrower (a power of two
    /// at most `width`, at least 1). Only on an empty queue.
    pub fn set_span(&mut self, span: u64, width: u64) {
        debug_assert!(
            self.is_empty(),
            "the buckets of the keys in it would change"
        );
        self.shift = 63 - width.max(1).leading_zeros();
        // The span, and a bucket either side for the rounding.
        let n = (span >> self.shift)
            .saturating_add(2)
            .min(1 << 20)
            .next_power_of_two()
            .max(64);
        self.mask = n - 1;
        self.buckets.resize_with(n as usize, Vec::new);
        self.buckets.truncate(n as usize);
        self.full.clear();
        self.full.resize((n as usize).div_ceil(64), 0);
        self.clear();
    }

    /// Empties the queue, keeping its memory.
    pub fn clear(&mut self) {
        for b in &mut self.buckets {
            b.clear();
        }
        self.full.iter_mut().for_each(|w| *w = 0);
        self.far.clear();
        self.current = 0;
        self.seq = 0;
        self.len = 0;
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Adds an item.
    #[inline(always)]
    pub fn push(&mut self, k: u64, item: T) {
        let b = k >> self.shift;
        self.len += 1;
        if b > self.current && b - self.current <= self.mask {
            // Within the ring, after the current bucket.
            let i = (b & self.mask) as usize;
            self.buckets[i].push((k, item));
            self.full[i / 64] |= 1 << (i % 64);
        } else if b <= self.current {
            let cur = &mut self.buckets[(self.current & self.mask) as usize];
            match cur.last() {
                Some(&(top, _)) if k > top => {
                    let at = cur.partition_point(|&(x, _)| x >= k);
                    cur.insert(at, (k, item));
                }
                _ => cur.push((k, item)),
            }
        } else {
            // Among equal keys the far heap takes out the greatest `seq`
            // first: here the earliest pushed, so that they reach their
            // bucket in the order pushed (and its stable sort puts the last
            // pushed on top).
            self.far.push(Late {
                key: k,
                seq: u64::MAX - self.seq,
                item,
            });
            self.seq += 1;
        }
    }

    /// Takes out an item with the least key: `(key, item)`.
    #[inline(always)]
    pub fn pop(&mut self) -> Option<(u64, T)> {
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        loop {
            if let Some(x) = self.buckets[(self.current & self.mask) as usize].pop() {
                return Some(x);
            }
            self.advance();
        }
    }

    /// Makes the next non-empty bucket current (the current one is empty),
    /// bringing in the far keys that the ring reaches then, and sorts it.
    #[inline(never)]
    fn advance(&mut self) {
        let n = self.mask + 1;
        let from = (self.current + 1) & self.mask;
        // The first non-empty bucket at or after `from`, around the ring.
        let next = (0..=self.full.len()).find_map(|j| {
            let w = (from as usize / 64 + j) % self.full.len();
            let mut bits = self.full[w];
            if j == 0 {
                bits &= !0 << (from % 64);
            } else if j == self.full.len() {
                bits &= !(!0 << (from % 64));
            }
            (bits != 0).then(|| (w * 64) as u64 + bits.trailing_zeros() as u64)
        });
        self.current = match next {
            Some(i) => self.current + 1 + (i.wrapping_sub(from) & self.mask),
            None => {
                let far = self.far.peek().expect("a non-empty queue has a key");
                far.key >> self.shift
            }
        };
        let i = (self.current & self.mask) as usize;
        self.full[i / 64] &= !(1 << (i % 64));
        while let Some(f) = self.far.peek() {
            let b = f.key >> self.shift;
            if b - self.current >= n {
                break;
            }
            let f = self.far.pop().expect("peeked");
            let j = (b & self.mask) as usize;
            self.buckets[j].push((f.key, f.item));
            if j != i {
                self.full[j / 64] |= 1 << (j % 64);
            }
        }
        sort_descending(&mut self.buckets[i]);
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

    /// Pops of a [`DialQueue`] against a sorted reference, items and all
    /// (among equal keys the last pushed first), for any keys: within the
    /// span above the last taken out (the fast case), beyond it (the far
    /// heap), at the edges of the ring's buckets, below the last (the
    /// current bucket), from `base` up; drained now and then.
    fn dial_against_reference(span: u64, width: u64, seed: u64, spread: u64, base: u64) {
        let mut x = seed | 1;
        let mut rand = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let mut q = DialQueue::new();
        q.set_span(span, width);
        let w = (q.mask + 1) << q.shift; // the keys the ring covers
        // (key, item), the least key last and among equal keys the last
        // pushed: the reference order.
        let mut reference: Vec<(u64, u32)> = Vec::new();
        let mut last = base;
        for i in 0..20_000u32 {
            let r = rand();
            let k = match r % 10 {
                0 => last.saturating_sub(r >> 40 & 1023), // below the last
                1 => last.saturating_add((r >> 8) % (spread * 4 + 1)), // far too
                2 => last,
                3 => (last >> q.shift << q.shift).saturating_add(w - (r >> 8) % 2), // the ring's end
                4 => last.saturating_add((r >> 8) % 3),                             // ties
                _ => last.saturating_add((r >> 8) % (spread + 1)),
            };
            q.push(k, i);
            let at = reference.partition_point(|&(x, _)| x >= k);
            reference.insert(at, (k, i));
            assert_eq!(q.len(), reference.len());
            let drain = r % 4000 == 7;
            while rand() % 5 < 3 || drain && !reference.is_empty() {
                let Some(want) = reference.pop() else { break };
                let got = q.pop().expect("not empty");
                assert_eq!(
                    got, want,
                    "span {span}, width {width}, base {base}, push {i}"
                );
                last = got.0;
            }
        }
        while let Some(want) = reference.pop() {
            assert_eq!(q.pop(), Some(want));
        }
        assert!(q.is_empty() && q.pop().is_none());
    }

    #[test]
    fn dial_queue_pops_the_least_key_for_any_keys() {
        for (span, width, spread) in [
            (1000, 16, 1000),
            (1000, 16, 100),
            (1000, 31, 5000),
            (64, 1, 64),
            (64, 1, 1000),
            (3, 1, 10),
            (0, 0, 10),
            (1 << 40, 1 << 30, 1 << 40),
            (1 << 40, 1 << 30, 1 << 36),
        ] {
            for base in [0, 12_345, 1 << 49, 1 << 62] {
                for seed in [1, 0x2545_f491_4f6c_dd1d] {
                    dial_against_reference(span, width, seed, spread, base);
                }
            }
        }
    }

    #[test]
    fn dial_queue_orders_extreme_keys_and_spans() {
        let mut q = DialQueue::new();
        q.set_span(10, 1);
        q.push(u64::MAX, 'a');
        q.push(0, 'b');
        q.push(u64::MAX - 1, 'c');
        assert_eq!(q.pop(), Some((0, 'b')));
        assert_eq!(q.pop(), Some((u64::MAX - 1, 'c')));
        q.push(1, 'd'); // below the current bucket
        assert_eq!(q.pop(), Some((1, 'd')));
        assert_eq!(q.pop(), Some((u64::MAX, 'a')));
        let mut q = DialQueue::new();
        q.set_span(u64::MAX, 1); // capped at 2^20 buckets
        assert_eq!(q.mask + 1, 1 << 20);
        q.push(5, 1);
        assert_eq!(q.pop(), Some((5, 1)));
    }

    #[test]
    fn dial_queue_keeps_its_ring_at_the_least_key_not_the_first() {
        // The first key pushed is above the others (as the first move of a
        // search away from the goal is): the ring must start at the least,
        // not put the rest into one bucket, an insertion each.
        let mut q = DialQueue::new();
        q.set_span(100, 1);
        q.push(60, 0u32);
        for i in 1..1000u32 {
            q.push(10 + (i % 40) as u64, i);
        }
        assert_eq!(q.pop().map(|x| x.0), Some(10));
        let current = q.buckets[(q.current & q.mask) as usize].len();
        assert!(current < 30, "{current} items in the current bucket");
        // And emptied mid-way, it stays where the last key taken out was.
        while q.pop().is_some() {}
        q.push(90, 1);
        q.push(70, 2);
        assert_eq!(q.pop(), Some((70, 2)));
        assert_eq!(q.buckets[(q.current & q.mask) as usize].len(), 0);
    }

    #[test]
    fn dial_queue_goes_round_its_ring_many_times() {
        // Keys rising by up to the span above the least, as A*'s do, over
        // a hundred lengths of the ring (1024 keys: 128 buckets of 8).
        let mut q = DialQueue::new();
        q.set_span(640, 10);
        let mut x: u64 = 99;
        let mut last = 0;
        let mut n = 0;
        for i in 0..50_000u32 {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            q.push(last + (x >> 33) % 641, i);
            n += 1;
            if q.len() > 50 {
                let (k, _) = q.pop().expect("not empty");
                assert!(k >= last, "{k} after {last}");
                last = k;
                n -= 1;
            }
        }
        assert!(last > 100 * 1024, "the keys went round the ring: {last}");
        assert_eq!(q.len(), n);
        while let Some((k, _)) = q.pop() {
            assert!(k >= last);
            last = k;
        }
    }

    #[test]
    fn dial_queue_equal_keys_come_out_last_in_first_out() {
        let mut q = DialQueue::new();
        q.set_span(100, 4);
        q.push(50, 0);
        q.push(7, 1);
        q.push(7, 2);
        q.push(9, 3);
        assert_eq!(q.pop(), Some((7, 2)));
        // Into the current bucket: 7 again, below its least (9), goes on
        // top; 8 goes between.
        q.push(7, 4);
        q.push(8, 5);
        q.push(1000, 6); // far
        q.push(50, 7);
        let out: Vec<_> = std::iter::from_fn(|| q.pop()).collect();
        assert_eq!(
            out,
            [(7, 4), (7, 1), (8, 5), (9, 3), (50, 7), (50, 0), (1000, 6)]
        );
    }
}
