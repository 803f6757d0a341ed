//! The open lists: a radix heap ([`RadixHeap`]), a priority queue for keys
//! that never go below the last one taken out, which is what A* with a
//! consistent heuristic (and Dijkstra's algorithm) produce; and, for
//! whole-number keys that also stay within a known span above it, Dial's
//! buckets on a ring ([`DialQueue`]).

mod dial;
mod radix;

pub use dial::DialQueue;
pub use radix::RadixHeap;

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
