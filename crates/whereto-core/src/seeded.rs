//! Seeded shuffles that give the same order on every machine and with any version of
//! `rand`: they use only the raw ChaCha8 stream (32-bit draws, rejection sampling).

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::Rng;

/// Shuffle `items` in place (Fisher–Yates from the back).
pub fn shuffle<T>(items: &mut [T], rng: &mut ChaCha8Rng) {
    for i in (1..items.len()).rev() {
        let j = uniform_below(rng, i as u32 + 1) as usize;
        items.swap(i, j);
    }
}

/// Unbiased integer in `0..n` by rejection sampling on 32-bit draws.
fn uniform_below(rng: &mut ChaCha8Rng, n: u32) -> u32 {
    let limit = u32::MAX - u32::MAX % n;
    loop {
        let x = rng.next_u32();
        if x < limit {
            return x % n;
        }
    }
}
