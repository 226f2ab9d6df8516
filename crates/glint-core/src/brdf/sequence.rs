//! Deterministic low-discrepancy sequences in [0, 1)².
//!
//! - Hammersley: (i/n, radical inverse base 2 of i).
//! - Sobol (first two dimensions, a (0,2)-sequence) with Owen scrambling by the hash-based
//!   nested uniform scramble of Burley 2020 ("Practical Hash-based Owen Scrambling"); the
//!   seed selects the scramble, so sequences are reproducible.

/// Van der Corput radical inverse in base 2 of `i`, as a fraction of 2³².
#[inline]
pub fn radical_inverse_bits(i: u32) -> u32 {
    i.reverse_bits()
}

#[inline]
fn to_unit(bits: u32) -> f64 {
    bits as f64 * (1.0 / 4_294_967_296.0)
}

/// The i-th of n Hammersley points.
#[inline]
pub fn hammersley(i: u32, n: u32) -> [f64; 2] {
    [
        (i as f64 + 0.5) / n as f64,
        to_unit(radical_inverse_bits(i)),
    ]
}

/// Second Sobol dimension (generator matrix from the polynomial x + 1).
#[inline]
fn sobol_dim1(mut i: u32) -> u32 {
    let mut v = 1u32 << 31;
    let mut r = 0;
    while i != 0 {
        if i & 1 != 0 {
            r ^= v;
        }
        i >>= 1;
        v ^= v >> 1;
    }
    r
}

/// Laine–Karras style hash permutation used by Burley's scramble.
#[inline]
fn laine_karras(mut x: u32, seed: u32) -> u32 {
    x = x.wrapping_add(seed);
    x ^= x.wrapping_mul(0x6c50_b47c);
    x ^= x.wrapping_mul(0xb82f_1e52);
    x ^= x.wrapping_mul(0xc7af_e638);
    x ^= x.wrapping_mul(0x8d22_f6e6);
    x
}

/// Owen (nested uniform) scramble of a 32-bit fixed-point value.
#[inline]
pub fn owen_scramble(x: u32, seed: u32) -> u32 {
    laine_karras(x.reverse_bits(), seed).reverse_bits()
}

/// A 32-bit mix of a seed and a dimension index.
#[inline]
pub fn hash_u32(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^= x >> 16;
    x
}

/// The i-th point of the Owen-scrambled 2D Sobol sequence for `seed`.
#[inline]
pub fn sobol_owen(i: u32, seed: u32) -> [f64; 2] {
    let index = owen_scramble(i, hash_u32(seed ^ 0xa511_e9b3));
    let x = owen_scramble(
        index.reverse_bits(),
        hash_u32(seed.wrapping_add(0x68bc_21eb)),
    );
    let y = owen_scramble(sobol_dim1(index), hash_u32(seed.wrapping_add(0x02e5_be93)));
    [to_unit(x), to_unit(y)]
}
