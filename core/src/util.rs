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
}
