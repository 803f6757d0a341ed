//! Dial's buckets on a ring.

use super::{Late, sort_descending};

/// A bucket queue for exact whole-number keys that, once the least key is
/// taken out, all lie within a known span above it: Dial's buckets
/// (Dial, "Algorithm 360", 1969) on a ring, each bucket `2^shift` keys
/// wide. A* with a consistent heuristic has such keys: a key pushed while
/// the least key taken out is `f` is at most `f + 2c` for the dearest move
/// `c`, and never below `f`. Beside the radix heap
/// ([`RadixHeap`](super::RadixHeap)) it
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
