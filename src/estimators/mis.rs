//! Multiple importance sampling heuristics (Veach 1997, ch. 9, eqs. 9.4 and 9.6; one
//! sample from each of two strategies): the weight of a sample drawn by the strategy of
//! density `p_this` when the other would have drawn it with density `p_other`, both in
//! the same measure. The weights of the two strategies sum to 1 wherever either is > 0.
//! A closed set, dispatched by tag (as pbrt-v4's tagged pointers are). After a delta
//! BSDF vertex no heuristic is consulted: there the BSDF strategy is the only one
//! (see [`super::walk`]).

/// Which heuristic weighs the two strategies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Heuristic {
    /// `p_this / (p_this + p_other)` (Veach 1997, eq. 9.4).
    Balance,
    /// `p_thisᵝ / (p_thisᵝ + p_otherᵝ)` (Veach 1997, eq. 9.6; `β = 2` is the usual choice,
    /// [`Heuristic::POWER`]).
    Power { exponent: f64 },
}

impl Heuristic {
    /// The power heuristic with `β = 2`.
    pub const POWER: Heuristic = Heuristic::Power { exponent: 2.0 };

    #[inline]
    pub fn weight(&self, p_this: f64, p_other: f64) -> f64 {
        match *self {
            Heuristic::Balance => {
                if p_this == 0.0 {
                    0.0
                } else {
                    p_this / (p_this + p_other)
                }
            }
            Heuristic::Power { exponent } => power(exponent, p_this, p_other),
        }
    }

    pub fn name(&self) -> String {
        match self {
            Heuristic::Balance => "balance".into(),
            Heuristic::Power { exponent } => format!("power (β = {exponent})"),
        }
    }
}

/// The power heuristic divided through by `p_this`: `1/(1 + (p_other/p_this)ᵝ)`, which
/// cannot overflow.
fn power(exponent: f64, p_this: f64, p_other: f64) -> f64 {
    if p_this == 0.0 {
        return 0.0;
    }
    if p_this.is_infinite() {
        return if p_other.is_infinite() { 0.5 } else { 1.0 };
    }
    let r = p_other / p_this;
    let rb = if exponent == 2.0 {
        r * r
    } else {
        r.powf(exponent)
    };
    1.0 / (1.0 + rb)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_sum_to_one() {
        let hs = [
            Heuristic::Balance,
            Heuristic::POWER,
            Heuristic::Power { exponent: 3.0 },
        ];
        for h in hs {
            for (a, b) in [(1.0, 2.0), (0.3, 1e-9), (5.0, 0.0), (1e300, 1e-300)] {
                let s = h.weight(a, b) + h.weight(b, a);
                assert!((s - 1.0).abs() < 1e-14, "{}: {a}, {b}: {s}", h.name());
            }
            assert_eq!(h.weight(0.0, 1.0), 0.0);
            assert_eq!(h.weight(1.0, 0.0), 1.0);
        }
        // Sibling: balance for one strategy with power for the other does not sum to 1.
        let s = Heuristic::Balance.weight(2.0, 1.0) + Heuristic::POWER.weight(1.0, 2.0);
        assert!((s - 1.0).abs() > 0.1);
    }
}
