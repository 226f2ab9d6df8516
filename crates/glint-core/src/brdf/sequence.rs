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

/// The second Sobol dimension with its bits reversed, in five shift–mask–XOR steps: the
/// generator matrix is Pascal's triangle mod 2, whose column j has bit 31 − m set exactly
/// when m ⊆ j as bit sets (Lucas), so bit m of the reversed result is the XOR of the bits
/// j ⊇ m of `i` — the superset transform over the five index bits.
#[inline(always)]
fn sobol_dim1_reversed(mut i: u32) -> u32 {
    i ^= (i >> 1) & 0x5555_5555;
    i ^= (i >> 2) & 0x3333_3333;
    i ^= (i >> 4) & 0x0f0f_0f0f;
    i ^= (i >> 8) & 0x00ff_00ff;
    i ^= (i >> 16) & 0x0000_ffff;
    i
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
    let [x, y] = sobol_owen_bits(i, seed);
    [to_unit(x), to_unit(y)]
}

/// [`sobol_owen`] as 32-bit fixed-point fractions (the point is bits / 2³²).
#[inline]
pub fn sobol_owen_bits(i: u32, seed: u32) -> [u32; 2] {
    SobolOwen::new(seed).bits(i)
}

/// The Owen-scrambled Sobol sequence of one seed, its three scramble seeds hashed once
/// (for loops over many points of one sequence).
#[derive(Clone, Copy, Debug)]
pub struct SobolOwen {
    index: u32,
    x: u32,
    y: u32,
}

impl SobolOwen {
    /// The sequence of `seed`.
    #[inline]
    pub fn new(seed: u32) -> SobolOwen {
        SobolOwen {
            index: hash_u32(seed ^ 0xa511_e9b3),
            x: hash_u32(seed.wrapping_add(0x68bc_21eb)),
            y: hash_u32(seed.wrapping_add(0x02e5_be93)),
        }
    }

    /// Point `i` as 32-bit fixed-point fractions ([`sobol_owen_bits`]).
    ///
    /// With a = LK(rev i) the scrambled index is rev a, and the pair reduces to
    /// x = rev LK(rev a, s_x) and y = rev LK(rev sobol₁(rev a), s_y) = rev LK(zeta(rev a),
    /// s_y) (rev rev = id; `sobol_dim1_reversed`): four bit reversals instead of seven,
    /// the same bits.
    #[inline]
    pub fn bits(&self, i: u32) -> [u32; 2] {
        let index = laine_karras(i.reverse_bits(), self.index).reverse_bits();
        let x = laine_karras(index, self.x).reverse_bits();
        let y = laine_karras(sobol_dim1_reversed(index), self.y).reverse_bits();
        [x, y]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The generator matrix applied bit by bit, the textbook way.
    fn sobol_dim1_bitwise(mut i: u32) -> u32 {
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

    /// The second Sobol dimension (generator matrix from the polynomial x + 1).
    fn sobol_dim1(i: u32) -> u32 {
        sobol_dim1_reversed(i).reverse_bits()
    }

    #[test]
    fn the_superset_transform_is_the_bitwise_generator() {
        let mut x = 0x1234_5678u32;
        for i in (0..70_000u32).chain([u32::MAX, 1 << 31, 0x8000_0001]) {
            assert_eq!(sobol_dim1(i), sobol_dim1_bitwise(i), "index {i}");
            x = hash_u32(x);
            assert_eq!(sobol_dim1(x), sobol_dim1_bitwise(x), "index {x}");
        }
    }

    #[test]
    fn points_are_the_scrambles_of_the_textbook_formula() {
        // Owen-scrambled index, then each dimension scrambled on its own (Burley 2020).
        let textbook = |i: u32, seed: u32| {
            let index = owen_scramble(i, hash_u32(seed ^ 0xa511_e9b3));
            [
                owen_scramble(
                    index.reverse_bits(),
                    hash_u32(seed.wrapping_add(0x68bc_21eb)),
                ),
                owen_scramble(
                    sobol_dim1_bitwise(index),
                    hash_u32(seed.wrapping_add(0x02e5_be93)),
                ),
            ]
        };
        for seed in [0u32, 1, 7, 43_956, 0xdead_beef] {
            let s = SobolOwen::new(seed);
            for i in (0..5000u32).chain([u32::MAX, 1 << 31]) {
                assert_eq!(s.bits(i), textbook(i, seed), "seed {seed} point {i}");
            }
        }
    }

    #[test]
    fn first_points_are_the_sobol_sequence() {
        // Unscrambled (0,2)-sequence: dimension 1 of 0..4 is 0, 1/2, 3/4, 1/4.
        let d1: Vec<f64> = (0..4).map(|i| to_unit(sobol_dim1(i))).collect();
        assert_eq!(d1, [0.0, 0.5, 0.75, 0.25]);
    }
}
