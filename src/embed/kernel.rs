//! `Y = W X` for a few columns `X` with AVX2 + FMA (chosen at run time): register tiles
//! of 4 weight rows × 3 columns (then × 1), reading the row-major weights once, without the copy
//! ("packing") a general gemm makes first. For a short text this product is bound by
//! reading the weights; the tiles keep twelve FMA chains in flight so the arithmetic
//! stays out of the way. Callers fall back to portable code when the CPU lacks the
//! features.

#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

/// Does this CPU run [`matmul`]?
pub(super) fn available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// `y[t·out + o] = Σ_k w[o·inp + k] · x[t·inp + k]` for `o < out`, `t < n`: `w` is
/// `out × inp` row-major, `x` and `y` are column-major with `n` columns. Returns `None`
/// when the CPU lacks AVX2/FMA or a slice is too short.
pub(super) fn matmul(w: &[f32], out: usize, inp: usize, x: &[f32], n: usize) -> Option<Vec<f32>> {
    if !available() || w.len() < out * inp || x.len() < inp * n {
        return None;
    }
    let mut y = vec![0.0f32; out * n];
    #[cfg(target_arch = "x86_64")]
    // SAFETY: `available()` checked that the CPU has AVX2 and FMA, the features
    // `matmul_avx2` is compiled for.
    unsafe {
        matmul_avx2(w, out, inp, x, n, &mut y)
    };
    Some(y)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn matmul_avx2(w: &[f32], out: usize, inp: usize, x: &[f32], n: usize, y: &mut [f32]) {
    let full = inp / 8 * 8;
    let mut o = 0;
    while o + 4 <= out {
        let rows = [o * inp, (o + 1) * inp, (o + 2) * inp, (o + 3) * inp];
        // The rows two tiles on, fetched during the first pass over these rows.
        let ahead = (o + 8) * inp;
        let mut t = 0;
        while t + 3 <= n {
            let ahead = if t == 0 { ahead } else { w.len() };
            let s = tile_4x3(
                w,
                rows,
                x,
                [t * inp, (t + 1) * inp, (t + 2) * inp],
                full,
                ahead,
            );
            for (c, col) in s.iter().enumerate() {
                for (r, v) in col.iter().enumerate() {
                    y[(t + c) * out + o + r] = *v + tail(w, rows[r], x, (t + c) * inp, full, inp);
                }
            }
            t += 3;
        }
        while t < n {
            let s = tile_4x1(w, rows, x, t * inp, full, (t == 0).then_some(ahead));
            for (r, v) in s.iter().enumerate() {
                y[t * out + o + r] = *v + tail(w, rows[r], x, t * inp, full, inp);
            }
            t += 1;
        }
        o += 4;
    }
    while o < out {
        for t in 0..n {
            let s = tile_4x1(w, [o * inp; 4], x, t * inp, full, None)[0];
            y[t * out + o] = s + tail(w, o * inp, x, t * inp, full, inp);
        }
        o += 1;
    }
}

/// The products past the last multiple of 8.
#[inline]
fn tail(w: &[f32], row: usize, x: &[f32], col: usize, full: usize, inp: usize) -> f32 {
    (full..inp).map(|k| w[row + k] * x[col + k]).sum()
}

/// Ask for the cache line holding `s[i]` (nothing happens past the end: a prefetch
/// never faults, and the address is computed without `unsafe` arithmetic).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
fn prefetch(s: &[f32], i: usize) {
    let p = s.as_ptr().wrapping_add(i.min(s.len())) as *const i8;
    _mm_prefetch::<_MM_HINT_T0>(p);
}

/// Load 8 floats starting at `s[i]`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
fn load8(s: &[f32], i: usize) -> __m256 {
    let chunk = &s[i..i + 8];
    // SAFETY: `chunk` holds exactly 8 floats (the slice above is bounds-checked) and
    // `loadu` has no alignment requirement.
    unsafe { _mm256_loadu_ps(chunk.as_ptr()) }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
fn hsum(v: __m256) -> f32 {
    let s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps::<1>(v));
    let s = _mm_add_ps(s, _mm_movehl_ps(s, s));
    let s = _mm_add_ss(s, _mm_shuffle_ps::<1>(s, s));
    _mm_cvtss_f32(s)
}

/// Four weight rows (offsets `r`) times three columns (offsets `c`) over `0..full`:
/// twelve accumulators, named so that they stay in registers.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
fn tile_4x3(
    w: &[f32],
    r: [usize; 4],
    x: &[f32],
    c: [usize; 3],
    full: usize,
    ahead: usize,
) -> [[f32; 4]; 3] {
    let z = _mm256_setzero_ps();
    let (mut a00, mut a01, mut a02, mut a10, mut a11, mut a12) = (z, z, z, z, z, z);
    let (mut a20, mut a21, mut a22, mut a30, mut a31, mut a32) = (z, z, z, z, z, z);
    let mut k = 0;
    while k < full {
        // Two cache lines per step of the rows two tiles further on: the memory system
        // fetches them while these are multiplied.
        prefetch(w, ahead + 4 * k);
        prefetch(w, ahead + 4 * k + 16);
        let x0 = load8(x, c[0] + k);
        let x1 = load8(x, c[1] + k);
        let x2 = load8(x, c[2] + k);
        let w0 = load8(w, r[0] + k);
        a00 = _mm256_fmadd_ps(w0, x0, a00);
        a01 = _mm256_fmadd_ps(w0, x1, a01);
        a02 = _mm256_fmadd_ps(w0, x2, a02);
        let w1 = load8(w, r[1] + k);
        a10 = _mm256_fmadd_ps(w1, x0, a10);
        a11 = _mm256_fmadd_ps(w1, x1, a11);
        a12 = _mm256_fmadd_ps(w1, x2, a12);
        let w2 = load8(w, r[2] + k);
        a20 = _mm256_fmadd_ps(w2, x0, a20);
        a21 = _mm256_fmadd_ps(w2, x1, a21);
        a22 = _mm256_fmadd_ps(w2, x2, a22);
        let w3 = load8(w, r[3] + k);
        a30 = _mm256_fmadd_ps(w3, x0, a30);
        a31 = _mm256_fmadd_ps(w3, x1, a31);
        a32 = _mm256_fmadd_ps(w3, x2, a32);
        k += 8;
    }
    [
        [hsum(a00), hsum(a10), hsum(a20), hsum(a30)],
        [hsum(a01), hsum(a11), hsum(a21), hsum(a31)],
        [hsum(a02), hsum(a12), hsum(a22), hsum(a32)],
    ]
}

/// Four weight rows times one column over `0..full`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
fn tile_4x1(
    w: &[f32],
    r: [usize; 4],
    x: &[f32],
    c: usize,
    full: usize,
    ahead: Option<usize>,
) -> [f32; 4] {
    let z = _mm256_setzero_ps();
    let (mut a0, mut a1, mut a2, mut a3) = (z, z, z, z);
    let mut k = 0;
    while k < full {
        if let Some(ahead) = ahead {
            prefetch(w, ahead + 4 * k);
            prefetch(w, ahead + 4 * k + 16);
        }
        let xv = load8(x, c + k);
        a0 = _mm256_fmadd_ps(load8(w, r[0] + k), xv, a0);
        a1 = _mm256_fmadd_ps(load8(w, r[1] + k), xv, a1);
        a2 = _mm256_fmadd_ps(load8(w, r[2] + k), xv, a2);
        a3 = _mm256_fmadd_ps(load8(w, r[3] + k), xv, a3);
        k += 8;
    }
    [hsum(a0), hsum(a1), hsum(a2), hsum(a3)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_a_plain_product() {
        if !available() {
            eprintln!("skipped: this CPU has no AVX2/FMA");
            return;
        }
        for (out, inp, n) in [(9, 20, 1), (12, 384, 5), (7, 16, 8), (4, 8, 3), (1, 3, 2)] {
            let w: Vec<f32> = (0..out * inp)
                .map(|i| ((i * 37 % 101) as f32 - 50.0) / 50.0)
                .collect();
            let x: Vec<f32> = (0..inp * n)
                .map(|i| ((i * 53 % 89) as f32 - 44.0) / 44.0)
                .collect();
            let y = matmul(&w, out, inp, &x, n).unwrap();
            for t in 0..n {
                for o in 0..out {
                    let want: f64 = (0..inp)
                        .map(|k| w[o * inp + k] as f64 * x[t * inp + k] as f64)
                        .sum();
                    let got = y[t * out + o] as f64;
                    assert!(
                        (got - want).abs() < 1e-4,
                        "{out}x{inp}x{n} [{o},{t}]: {got} vs {want}"
                    );
                }
            }
        }
        assert!(
            matmul(&[0.0; 3], 2, 2, &[0.0; 2], 1).is_none(),
            "short slices"
        );
    }
}
