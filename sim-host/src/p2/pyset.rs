//! CPython's set iteration order for `(row, column)` tuples, emulated: the published code
//! rebuilds every region as `list(set(...))` at every region merge, so its ties among equally
//! good cells are broken in this order (CU-LVP's Q2). Tuple hash as CPython 3.8+ (xxHash
//! lanes over the two ints), the set's open addressing as CPython 3.11 (`set_add_entry`,
//! `set_insert_clean`, `set_table_resize`, `set_merge`): 8 slots to start, 9 linear probes,
//! then perturbed probing, growth to more than 4x the used slots at 60% fill.

const PRIME_1: u64 = 11_400_714_785_074_694_791;
const PRIME_2: u64 = 14_029_467_366_897_019_727;
const PRIME_5: u64 = 2_870_177_450_012_600_261;
const LINEAR_PROBES: usize = 9;
const MIN_SIZE: usize = 8;

/// `hash((row, col))` in CPython 3.8+ on a 64-bit build (small non-negative ints hash to
/// themselves).
pub(crate) fn tuple_hash(row: usize, col: usize) -> u64 {
    let mut acc = PRIME_5;
    for lane in [row as u64, col as u64] {
        acc = acc.wrapping_add(lane.wrapping_mul(PRIME_2));
        acc = acc.rotate_left(31);
        acc = acc.wrapping_mul(PRIME_1);
    }
    acc = acc.wrapping_add(2 ^ (PRIME_5 ^ 3_527_539));
    if acc == u64::MAX { 1_546_275_796 } else { acc }
}

/// A CPython set of cells. A slot holds `key + 1` (0: empty); a key's hash is `hash[key]`
/// (the tuple hash of the cell), so a slot compares keys only: equal keys have equal hashes.
/// The probing, the growth and the slot order are CPython's; the table is 4 bytes a slot
/// instead of the 16 of CPython's `(hash, key)` entries.
#[derive(Clone, Debug)]
pub(crate) struct PySet {
    table: Vec<u32>,
    fill: usize,
    /// The old table during a resize (kept for its allocation).
    spare: Vec<u32>,
}

impl Default for PySet {
    fn default() -> Self {
        PySet::new()
    }
}

impl PySet {
    pub(crate) fn new() -> PySet {
        PySet {
            table: vec![0; MIN_SIZE],
            fill: 0,
            spare: Vec::new(),
        }
    }

    fn mask(&self) -> usize {
        self.table.len() - 1
    }

    /// `set(list)`: the cells added in the list's order.
    pub(crate) fn from_list(cells: &[usize], hash: &[u64]) -> PySet {
        let mut s = PySet::new();
        s.assign_list(cells, hash);
        s
    }

    /// `self = set(list)`, reusing the allocations.
    pub(crate) fn assign_list(&mut self, cells: &[usize], hash: &[u64]) {
        self.table.clear();
        self.table.resize(MIN_SIZE, 0);
        self.fill = 0;
        for &c in cells {
            self.add(c, hash);
        }
    }

    /// `self = other` (a copy), reusing the allocations.
    pub(crate) fn assign(&mut self, other: &PySet) {
        self.table.clone_from(&other.table);
        self.fill = other.fill;
    }

    /// `set_add_entry`.
    pub(crate) fn add(&mut self, key: usize, hash: &[u64]) {
        let h = hash.get(key).copied().unwrap_or(0);
        let slot = key as u32 + 1;
        let mask = self.mask();
        let mut i = (h as usize) & mask;
        let mut perturb = h;
        loop {
            let probes = if i + LINEAR_PROBES <= mask {
                LINEAR_PROBES
            } else {
                0
            };
            for j in i..=i + probes {
                match self.table.get(j).copied() {
                    Some(0) => {
                        if let Some(e) = self.table.get_mut(j) {
                            *e = slot;
                        }
                        self.fill += 1;
                        if self.fill * 5 >= mask * 3 {
                            let used = self.fill;
                            self.resize(if used > 50_000 { used * 2 } else { used * 4 }, hash);
                        }
                        return;
                    }
                    Some(k) if k == slot => return,
                    _ => {}
                }
            }
            perturb >>= 5;
            i = i
                .wrapping_mul(5)
                .wrapping_add(1)
                .wrapping_add(perturb as usize)
                & mask;
        }
    }

    /// `set_insert_clean` into `table` (no duplicates, no dummies).
    fn insert_clean(table: &mut [u32], slot: u32, h: u64) {
        let mask = table.len() - 1;
        let mut i = (h as usize) & mask;
        let mut perturb = h;
        loop {
            let last = if i + LINEAR_PROBES <= mask {
                i + LINEAR_PROBES
            } else {
                i
            };
            if let Some(run) = table.get_mut(i..=last) {
                if let Some(e) = run.iter_mut().find(|e| **e == 0) {
                    *e = slot;
                    return;
                }
            }
            perturb >>= 5;
            i = i
                .wrapping_mul(5)
                .wrapping_add(1)
                .wrapping_add(perturb as usize)
                & mask;
        }
    }

    /// `set_table_resize`: the smallest power of two above `min_used`, entries reinserted in
    /// slot order.
    fn resize(&mut self, min_used: usize, hash: &[u64]) {
        let mut size = MIN_SIZE;
        while size <= min_used {
            size <<= 1;
        }
        std::mem::swap(&mut self.table, &mut self.spare);
        self.table.clear();
        self.table.resize(size, 0);
        for &slot in self.spare.iter().filter(|&&s| s != 0) {
            let h = hash.get(slot as usize - 1).copied().unwrap_or(0);
            Self::insert_clean(&mut self.table, slot, h);
        }
    }

    /// `self |= other` (`set_merge`).
    pub(crate) fn merge(&mut self, other: &PySet, hash: &[u64]) {
        if other.fill == 0 {
            return;
        }
        if (self.fill + other.fill) * 5 >= self.mask() * 3 {
            self.resize((self.fill + other.fill) * 2, hash);
        }
        if self.fill == 0 {
            if self.table.len() == other.table.len() {
                self.table.copy_from_slice(&other.table);
            } else {
                for &slot in other.table.iter().filter(|&&s| s != 0) {
                    let h = hash.get(slot as usize - 1).copied().unwrap_or(0);
                    Self::insert_clean(&mut self.table, slot, h);
                }
            }
            self.fill = other.fill;
            return;
        }
        for &slot in other.table.iter().filter(|&&s| s != 0) {
            self.add(slot as usize - 1, hash);
        }
    }

    /// `set | other`: a copy of `self` (merged into an empty set), then `other` merged.
    pub(crate) fn union(&self, other: &PySet, hash: &[u64]) -> PySet {
        let mut s = PySet::new();
        s.merge(self, hash);
        s.merge(other, hash);
        s
    }

    /// The cells in slot order (`list(set)` is these).
    pub(crate) fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.table
            .iter()
            .filter(|&&s| s != 0)
            .map(|&s| s as usize - 1)
    }

    /// `list(set)`: the cells in slot order.
    pub(crate) fn to_list(&self) -> Vec<usize> {
        let mut v = Vec::with_capacity(self.fill);
        self.write_list(&mut v);
        v
    }

    /// `out = list(set)`, reusing `out`'s allocation.
    pub(crate) fn write_list(&self, out: &mut Vec<usize>) {
        out.clear();
        out.extend(self.iter());
    }

    /// `list(set) == list`, without building the list.
    pub(crate) fn lists_as(&self, list: &[usize]) -> bool {
        self.fill == list.len() && self.iter().eq(list.iter().copied())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tuple_hash_is_cpythons() {
        // CPython 3.11.7: hash((1, 2)).
        assert_eq!(tuple_hash(1, 2) as i64, -3_550_055_125_485_641_917);
    }

    /// Orders printed by CPython 3.11.7 (`list(set(...))`) on cells of a 20-column grid.
    #[test]
    fn set_orders_are_cpythons() {
        let cols = 20;
        let hashes: Vec<u64> = (0..cols * cols)
            .map(|i| tuple_hash(i / cols, i % cols))
            .collect();
        let cells = |v: &[(usize, usize)]| v.iter().map(|&(r, c)| r * cols + c).collect::<Vec<_>>();
        let l1: Vec<(usize, usize)> = (1..6).flat_map(|r| (1..8).map(move |c| (r, c))).collect();
        let l2: Vec<(usize, usize)> = (4..12).flat_map(|r| (3..13).map(move |c| (r, c))).collect();
        let (c1, c2) = (cells(&l1), cells(&l2));
        let small = PySet::from_list(
            &cells(&[
                (1, 1),
                (1, 2),
                (1, 3),
                (2, 1),
                (2, 2),
                (2, 3),
                (3, 1),
                (5, 7),
                (9, 9),
                (4, 4),
            ]),
            &hashes,
        );
        assert_eq!(
            small.to_list(),
            cells(&[
                (4, 4),
                (1, 2),
                (2, 1),
                (9, 9),
                (3, 1),
                (1, 1),
                (5, 7),
                (2, 3),
                (2, 2),
                (1, 3)
            ])
        );
        let vectors = include_str!("pyset_vectors.txt");
        let parsed: Vec<Vec<usize>> = vectors
            .lines()
            .map(|l| {
                let nums: Vec<usize> = l
                    .split(|ch: char| !ch.is_ascii_digit())
                    .filter(|s| !s.is_empty())
                    .map(|s| s.parse().unwrap())
                    .collect();
                nums.chunks(2).map(|p| p[0] * cols + p[1]).collect()
            })
            .collect();
        assert_eq!(PySet::from_list(&c1, &hashes).to_list(), parsed[0]);
        let mut a = PySet::from_list(&c1, &hashes);
        a.merge(&PySet::from_list(&c2, &hashes), &hashes);
        assert_eq!(a.to_list(), parsed[1]);
        let mut b = PySet::from_list(&c2[..3], &hashes);
        b.merge(&PySet::from_list(&c1, &hashes), &hashes);
        assert_eq!(b.to_list(), parsed[2]);
        let u = PySet::from_list(&c1, &hashes).union(&PySet::from_list(&c2[..4], &hashes), &hashes);
        assert_eq!(u.to_list(), parsed[3]);
    }
}
