//! Small helpers: on the caller's random source, unbiased bounded integers and unit floats;
//! and a bounded collect that cannot panic.

use heapless::Vec;
use rand_core::Rng;

/// The first `N` items of `items` in a `heapless::Vec` (heapless's own `collect` panics on
/// more; callers pass at most `N`, so none is dropped).
pub(crate) fn first_n<T, const N: usize>(items: impl IntoIterator<Item = T>) -> Vec<T, N> {
    let mut out = Vec::new();
    for x in items {
        if out.push(x).is_err() {
            break;
        }
    }
    out
}

/// `buf.copy_within(src, dest)` (a move: the ranges may overlap) with every index checked:
/// false, and nothing moved, where `copy_within` would panic (`src` reversed or past the end,
/// or the destination past the end).
pub(crate) fn move_within(buf: &mut [u8], src: core::ops::Range<usize>, dest: usize) -> bool {
    let Some(count) = src.end.checked_sub(src.start) else {
        return false;
    };
    if src.end > buf.len() || dest.checked_add(count).is_none_or(|end| end > buf.len()) {
        return false;
    }
    let mut copy = |k: usize| {
        if let Some(&b) = buf.get(src.start + k) {
            if let Some(x) = buf.get_mut(dest + k) {
                *x = b;
            }
        }
    };
    // Front to back when moving toward the front, back to front otherwise: no byte is
    // overwritten before it is read.
    if dest <= src.start {
        (0..count).for_each(&mut copy);
    } else {
        (0..count).rev().for_each(&mut copy);
    }
    true
}

/// A uniform integer in `0..n` (0 when `n` is 0), without modulo bias (Lemire's method).
pub fn below<R: Rng + ?Sized>(rng: &mut R, n: u32) -> u32 {
    if n <= 1 {
        return 0;
    }
    let threshold = n.wrapping_neg() % n;
    loop {
        let m = u64::from(rng.next_u32()) * u64::from(n);
        if (m as u32) >= threshold {
            return (m >> 32) as u32;
        }
    }
}

/// A uniform `f64` in `[0, 1)` with 53 random bits.
pub fn unit_f64<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_core::SeedableRng;
    use rand_xoshiro::Xoshiro256PlusPlus;

    #[test]
    fn below_stays_in_range_and_covers_it() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
        let mut seen = [0u32; 5];
        for _ in 0..5000 {
            seen[below(&mut rng, 5) as usize] += 1;
        }
        assert!(seen.iter().all(|&n| n > 800 && n < 1200), "{seen:?}");
        assert_eq!(below(&mut rng, 0), 0);
        assert_eq!(below(&mut rng, 1), 0);
        let x = unit_f64(&mut rng);
        assert!((0.0..1.0).contains(&x));
    }

    /// `move_within` moves as `copy_within` does, overlapping either way, and refuses (moving
    /// nothing) exactly where `copy_within` would panic.
    #[test]
    fn move_within_is_a_checked_copy_within() {
        let base: [u8; 12] = core::array::from_fn(|i| i as u8 + 1);
        for start in 0..=13usize {
            for end in 0..=13usize {
                for dest in 0..=13usize {
                    let mut ours = base;
                    let moved = move_within(&mut ours, start..end, dest);
                    let fits = start <= end && end <= 12 && dest + (end - start) <= 12;
                    assert_eq!(moved, fits, "{start}..{end} to {dest}");
                    let mut theirs = base;
                    if fits {
                        theirs.copy_within(start..end, dest);
                    }
                    assert_eq!(ours, theirs, "{start}..{end} to {dest}");
                }
            }
        }
    }
}
