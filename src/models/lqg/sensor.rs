//! The angle-sensor model: `theta_meas = theta_true + sigma_theta * n`, `n ~ N(0, 1)`,
//! independent between the two sensors and between samples.
//!
//! The uniform generator is xoshiro256** (Blackman and Vigna, "Scrambled linear pseudorandom
//! number generators", ACM TOMS 47(4), 2021), seeded by expanding the 64-bit `seed` with
//! splitmix64 as its authors recommend. Normal deviates come from the Box–Muller transform,
//! which yields exactly one pair per call: one sample of the two sensors. Nothing allocates,
//! and a given seed always gives the same bits.
use crate::models::memory::MemoryVisitor;

/// splitmix64 (Steele, Lea and Flood, OOPSLA 2014): advances `state`, returns one output.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The xoshiro256** generator.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Xoshiro256 {
    s: [u64; 4],
}

impl Xoshiro256 {
    /// A generator whose 256-bit state is four splitmix64 outputs of `seed` (never all zero).
    pub fn new(seed: u64) -> Self {
        let mut sm = seed;
        let s = [
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
        ];
        Self { s }
    }

    /// Visits the 256-bit state.
    pub fn visit_memory(&mut self, visitor: &mut dyn MemoryVisitor) {
        self.s.iter_mut().for_each(|w| visitor.word(w));
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// A uniform deviate in the half-open interval `(0, 1]` (53 random bits).
    pub fn next_open01(&mut self) -> f64 {
        const SCALE: f64 = 1.0 / (1u64 << 53) as f64;
        ((self.next_u64() >> 11) + 1) as f64 * SCALE
    }

    /// Two independent standard normal deviates (Box–Muller).
    pub fn normal_pair(&mut self) -> (f64, f64) {
        let u1 = self.next_open01();
        let u2 = self.next_open01();
        let radius = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        (radius * c, radius * s)
    }
}

/// One sample of the two angle sensors of the SBW, hand wheel (`theta1`) and actuator pinion
/// (`theta2`): `(theta1 + sigma n1, theta2 + sigma n2)` with one fresh normal pair.
pub fn measure(rng: &mut Xoshiro256, sigma: f64, theta1: f64, theta2: f64) -> (f64, f64) {
    let (n1, n2) = rng.normal_pair();
    (theta1 + sigma * n1, theta2 + sigma * n2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xoshiro_matches_the_reference_sequence() {
        // Reference implementation (xoshiro256starstar.c) with s = {1, 2, 3, 4}.
        let mut g = Xoshiro256 { s: [1, 2, 3, 4] };
        let expected = [11520u64, 0, 1509978240, 1215971899390074240];
        for e in expected {
            assert_eq!(g.next_u64(), e);
        }
    }

    #[test]
    fn splitmix_matches_the_reference_value() {
        // splitmix64.c with x = 0: first output.
        let mut s = 0u64;
        assert_eq!(splitmix64(&mut s), 0xE220_A839_7B1D_CDAF);
    }

    #[test]
    fn normal_deviates_have_unit_variance() {
        let mut g = Xoshiro256::new(7);
        let n = 200_000;
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..n / 2 {
            let (a, b) = g.normal_pair();
            sum += a + b;
            sum2 += a * a + b * b;
        }
        let mean = sum / n as f64;
        let var = sum2 / n as f64 - mean * mean;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.01, "variance {var}");
    }

    #[test]
    fn uniform_never_returns_zero() {
        let mut g = Xoshiro256::new(0);
        for _ in 0..10_000 {
            let u = g.next_open01();
            assert!(u > 0.0 && u <= 1.0);
        }
    }
}
