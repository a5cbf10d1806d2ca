//! GraspIt's annealing schedule, neighbour function and acceptance rule
//! (GraspIt's `simAnn.cpp`; Miller and Allen 2004): `T(k) = T0 exp(-c
//! k^(1/D))` with `T0 = 1e6`, `c = 7`, `D = 8` and `k` counted from 30000;
//! the neighbour `v + J sign(u - 1/2) T ((1 + 1/T)^|2u - 1| - 1)`, redrawn
//! until in range (circular variables wrap); a worse state accepted with
//! probability `exp((E_old - E_new) 1e-6 / T)`.

use crate::math::rng::SplitMix64;

const T0: f64 = 1e6;
const COOLING: f64 = 7.0;
const DIMENSIONS: f64 = 8.0;
const K0: f64 = 30_000.0;
const ERR_ADJ: f64 = 1e-6;

/// One annealing variable: its range, its largest jump, and whether it wraps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    /// Smallest value.
    pub lower: f64,
    /// Largest value.
    pub upper: f64,
    /// The largest jump `J`.
    pub jump: f64,
    /// Wraps around (an angle).
    pub circular: bool,
}

impl Variable {
    /// The middle of the range.
    pub fn mid(&self) -> f64 {
        0.5 * (self.lower + self.upper)
    }
}

/// The temperature at step `k` (counted from 0; GraspIt's counter starts at 30000).
pub fn temperature(k: usize) -> f64 {
    T0 * (-COOLING * (K0 + k as f64).powf(1.0 / DIMENSIONS)).exp()
}

/// A neighbour of `v` at temperature `t`: redrawn until in range (up to 100
/// draws, then `v` itself); circular variables wrap instead.
pub fn neighbour(v: f64, var: &Variable, t: f64, rng: &mut SplitMix64) -> f64 {
    for _ in 0..100 {
        let u = rng.uniform();
        let y = (u - 0.5).signum() * t * ((1.0 + 1.0 / t).powf((2.0 * u - 1.0).abs()) - 1.0);
        let x = v + y * var.jump;
        if var.circular {
            let span = var.upper - var.lower;
            return var.lower + (x - var.lower).rem_euclid(span);
        }
        if (var.lower..=var.upper).contains(&x) {
            return x;
        }
    }
    v
}

/// Whether a move from energy `old` to `new` at temperature `t` is taken,
/// given a uniform draw `u`.
pub fn accept(old: f64, new: f64, t: f64, u: f64) -> bool {
    new < old || u < ((old - new) * ERR_ADJ / t).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schedule_cools_from_graspit_values() {
        let t0 = temperature(0);
        let expected = 1e6 * (-7.0 * 30_000f64.powf(0.125)).exp();
        assert!((t0 - expected).abs() <= 1e-12 * expected);
        assert!(temperature(45_000) < t0);
    }

    #[test]
    fn neighbours_stay_in_range_and_wrap() {
        let mut rng = SplitMix64::new(3);
        let bounded = Variable {
            lower: -1.0,
            upper: 2.0,
            jump: 1.5,
            circular: false,
        };
        let angle = Variable {
            lower: -3.0,
            upper: 3.0,
            jump: 2.0,
            circular: true,
        };
        let t = temperature(0);
        let mut moved = 0;
        for _ in 0..2000 {
            let x = neighbour(1.9, &bounded, t, &mut rng);
            assert!((-1.0..=2.0).contains(&x));
            moved += usize::from(x != 1.9);
            let a = neighbour(2.9, &angle, t, &mut rng);
            assert!((-3.0..3.0).contains(&a));
        }
        assert!(moved > 1000, "the neighbour hardly moves: {moved}");
    }

    #[test]
    fn better_states_are_always_taken() {
        assert!(accept(1.0, 0.5, 1e-5, 0.999_999));
        assert!(!accept(0.0, 10.0, 1e-5, 0.5));
    }
}
