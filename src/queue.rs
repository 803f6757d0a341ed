//! The open list: a radix heap, a priority queue for keys that never go
//! below the last one taken out, which is what A* with a consistent
//! heuristic (and Dijkstra's algorithm) produce.
//!
//! Keys are non-negative `f64`s, compared by their bits: for non-negative
//! floats the bit patterns order as the numbers do. Items live in 65
//! buckets; bucket `i > 0` holds keys whose highest bit differing from the
//! last key taken out is bit `i - 1`, and bucket 0 the keys equal to it.
//! Taking out the least key empties the lowest non-empty bucket into lower
//! ones, so each item moves at most 64 times in all: pushes are O(1) and
//! pops amortised O(log range) bit operations, with no comparisons of
//! whole entries along a tree.
//!
//! Among equal keys the last pushed comes out first, which among states of
//! equal F favours the one found last (usually the deepest).

/// A radix heap of `(key, item)`.
#[derive(Clone, Debug)]
pub struct RadixHeap<T> {
    buckets: Vec<Vec<(u64, T)>>,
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
            last: 0,
            len: 0,
        }
    }

    #[inline]
    fn bucket(&self, key: u64) -> usize {
        (64 - (key ^ self.last).leading_zeros()) as usize
    }

    /// Empties the heap, keeping its memory.
    pub fn clear(&mut self) {
        for b in &mut self.buckets {
            b.clear();
        }
        self.last = 0;
        self.len = 0;
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Adds an item. A key below the last one taken out (which a
    /// consistent heuristic only produces by a rounding error of an ulp or
    /// so) is raised to it.
    #[inline]
    pub fn push(&mut self, key: f64, item: T) {
        let k = key.max(0.0).to_bits().max(self.last);
        let b = self.bucket(k);
        self.buckets[b].push((k, item));
        self.len += 1;
    }

    /// Takes out an item with the least key: `(key, item)`.
    pub fn pop(&mut self) -> Option<(f64, T)> {
        if self.len == 0 {
            return None;
        }
        if self.buckets[0].is_empty() {
            let i = (1..65)
                .find(|&i| !self.buckets[i].is_empty())
                .expect("a non-empty heap has a non-empty bucket");
            let items = std::mem::take(&mut self.buckets[i]);
            self.last = items.iter().map(|x| x.0).min().expect("not empty");
            for &(k, item) in &items {
                let b = self.bucket(k);
                self.buckets[b].push((k, item));
            }
            // Keep the emptied bucket's memory for later.
            let mut items = items;
            items.clear();
            self.buckets[i] = items;
        }
        self.len -= 1;
        self.buckets[0]
            .pop()
            .map(|(k, item)| (f64::from_bits(k), item))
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
    fn equal_keys_come_out_last_in_first_out_and_low_keys_are_raised() {
        let mut h = RadixHeap::new();
        h.push(2.0, 'a');
        h.push(2.0, 'b');
        h.push(5.0, 'c');
        assert_eq!(h.pop(), Some((2.0, 'b')));
        h.push(1.0, 'd'); // below the last key: raised to 2
        assert_eq!(h.pop(), Some((2.0, 'd')));
        assert_eq!(h.pop(), Some((2.0, 'a')));
        assert_eq!(h.pop(), Some((5.0, 'c')));
        assert_eq!(h.pop(), None);
    }
}
