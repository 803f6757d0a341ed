//! The open list: a radix heap, a priority queue for keys that never go
//! below the last one taken out, which is what A* with a consistent
//! heuristic (and Dijkstra's algorithm) produce.
//!
//! Keys are non-negative `f64`s, whose bit patterns order as the numbers
//! do. Each key has a coarse image, `q`, its bits without the lowest 40 of
//! the mantissa (the key to 1 part in 4096), and the items live
//! in 65 buckets by it: bucket `i > 0` holds keys whose highest bit of `q`
//! differing from the last `q` taken out is bit `i - 1`, and bucket 0 the
//! keys whose `q` equals it. Taking out the least key empties the lowest
//! non-empty bucket into lower ones, so each item moves at most 64 times in
//! all: pushes are O(1) and pops amortised O(log range) bit operations.
//! The image matters for speed: sums of move costs that are equal but for
//! rounding differ in their last bits, and a radix heap on the bits
//! themselves would take every such variant out with a redistribution of
//! its own.
//!
//! The order is exact: bucket 0 is kept sorted by the keys themselves, so
//! keys that share an image still come out in order. Among equal keys the last pushed comes out first, which among
//! states of equal F favours the one found last (usually the deepest).

/// The coarse image of a key's bits (see the module's documentation).
#[inline]
fn coarse(bits: u64) -> u64 {
    bits >> 40
}

/// A radix heap of `(key, item)`.
#[derive(Clone, Debug)]
pub struct RadixHeap<T> {
    /// `(key bits, item)`; bucket 0 sorted by key, descending (least last).
    buckets: Vec<Vec<(u64, T)>>,
    /// Bit `i` is set when bucket `i` is not empty.
    nonempty: u128,
    /// The coarse image of the last key taken out.
    last: u64,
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
            buckets: (0..65).map(|_| Vec::new()).collect(),
            nonempty: 0,
            last: 0,
            len: 0,
        }
    }

    #[inline]
    fn bucket(&self, q: u64) -> usize {
        (64 - (q ^ self.last).leading_zeros()) as usize
    }

    /// Empties the heap, keeping its memory.
    pub fn clear(&mut self) {
        for b in &mut self.buckets {
            b.clear();
        }
        self.nonempty = 0;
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
    /// an ulp or so) goes to bucket 0, in order.
    #[inline(always)]
    pub fn push(&mut self, key: f64, item: T) {
        let k = key.max(0.0).to_bits();
        let b = self.bucket(coarse(k).max(self.last));
        match self.buckets[b].last() {
            Some(&(top, _)) if b == 0 && k > top => self.insert_sorted(k, item),
            _ => self.buckets[b].push((k, item)),
        }
        self.nonempty |= 1 << b;
        self.len += 1;
    }

    /// Puts an item into bucket 0 at its place, below the greater keys and
    /// above the equal and lesser ones (keys not above the top go on top).
    #[inline(never)]
    fn insert_sorted(&mut self, k: u64, item: T) {
        let b0 = &mut self.buckets[0];
        let at = b0.partition_point(|&(x, _)| x >= k);
        b0.insert(at, (k, item));
    }

    /// Takes out an item with the least key: `(key, item)`.
    #[inline]
    pub fn pop(&mut self) -> Option<(f64, T)> {
        if self.len == 0 {
            return None;
        }
        if self.nonempty & 1 == 0 {
            self.redistribute();
        }
        self.len -= 1;
        let out = self.buckets[0].pop();
        if self.buckets[0].is_empty() {
            self.nonempty &= !1;
        }
        out.map(|(k, item)| (f64::from_bits(k), item))
    }

    /// Empties the lowest non-empty bucket into lower ones, the least image
    /// in it becoming the last one taken out (so that it lands in bucket 0,
    /// which is empty before and sorted after).
    fn redistribute(&mut self) {
        let i = self.nonempty.trailing_zeros() as usize;
        debug_assert!((1..65).contains(&i), "a non-empty heap has a bucket");
        let mut items = std::mem::take(&mut self.buckets[i]);
        self.nonempty &= !(1 << i);
        // The image is monotone in the key: the least key has the least.
        self.last = coarse(items.iter().map(|x| x.0).min().expect("not empty"));
        for &(k, item) in &items {
            let b = self.bucket(coarse(k));
            self.buckets[b].push((k, item));
            self.nonempty |= 1 << b;
        }
        // Least key last; the sort is stable, so among equal keys the last
        // pushed stays on top.
        self.buckets[0].sort_by_key(|x| std::cmp::Reverse(x.0));
        // Keep the emptied bucket's memory for later.
        items.clear();
        self.buckets[i] = items;
    }

    /// Every item, in no particular order.
    pub fn iter(&self) -> impl Iterator<Item = &(u64, T)> {
        self.buckets.iter().flatten()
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
