//! Preference weights over the four constructs.

use serde::{Deserialize, Serialize};
use std::fmt;

/// The four constructs of the paper, in its canonical order (S, H, Se, C).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Construct {
    Spatial,
    Habitual,
    Semantic,
    Commonsense,
}

impl Construct {
    pub const ALL: [Construct; 4] = [
        Construct::Spatial,
        Construct::Habitual,
        Construct::Semantic,
        Construct::Commonsense,
    ];

    /// JSON key / short id: `spatial|habitual|semantic|commonsense`.
    pub fn key(self) -> &'static str {
        match self {
            Construct::Spatial => "spatial",
            Construct::Habitual => "habitual",
            Construct::Semantic => "semantic",
            Construct::Commonsense => "commonsense",
        }
    }

    /// The paper's name of the construct.
    pub fn title(self) -> &'static str {
        match self {
            Construct::Spatial => "spatial practicality",
            Construct::Habitual => "habitual convenience",
            Construct::Semantic => "semantic coherence",
            Construct::Commonsense => "commonsense appropriateness",
        }
    }

    pub fn index(self) -> usize {
        self as usize
    }

    pub fn from_key(s: &str) -> Option<Construct> {
        Construct::ALL.into_iter().find(|c| c.key() == s)
    }
}

impl fmt::Display for Construct {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.title())
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WeightsError {
    #[error("weight for {0} is not a number (it must be finite)")]
    NotANumber(&'static str),
    #[error("weight for {0} is negative ({n}); weights must be >= 0", n = crate::text::number(*.1))]
    Negative(&'static str, f64),
    #[error("all weights are zero; at least one construct must matter")]
    AllZero,
    #[error("expected 4 weights (spatial,habitual,semantic,commonsense), got {0}")]
    WrongCount(usize),
    #[error(
        "weight {position} ('{}') is not a number",
        crate::text::sanitize_snippet(text, 40)
    )]
    Unparsable { position: usize, text: String },
}

/// Normalised weights w ∈ [0, 1]⁴, Σ w = 1. Construct only through [`Weights::new`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Weights([f64; 4]);

impl Weights {
    /// Validate and normalise raw weights: rejects NaN/infinite, negative and all-zero.
    /// When the sum overflows (1e308 each), normalising divides by the largest weight
    /// first, so huge weights cannot turn into zeros; a result that is still not finite
    /// is refused rather than stored.
    pub fn new(raw: [f64; 4]) -> Result<Weights, WeightsError> {
        for (c, &w) in Construct::ALL.iter().zip(raw.iter()) {
            if !w.is_finite() {
                return Err(WeightsError::NotANumber(c.key()));
            }
            if w < 0.0 {
                return Err(WeightsError::Negative(c.key(), w));
            }
        }
        let max = raw.iter().copied().fold(0.0, f64::max);
        if max <= 0.0 {
            return Err(WeightsError::AllZero);
        }
        let sum: f64 = raw.iter().sum();
        let w = if sum.is_finite() && sum > 0.0 {
            raw.map(|w| w / sum)
        } else {
            // The sum overflowed: each weight scaled by the largest is in [0, 1] and the
            // largest is exactly 1, so the scaled sum is in [1, 4].
            let scaled = raw.map(|w| w / max);
            let sum: f64 = scaled.iter().sum();
            scaled.map(|w| w / sum)
        };
        if let Some(c) = Construct::ALL.iter().find(|c| !w[c.index()].is_finite()) {
            return Err(WeightsError::NotANumber(c.key()));
        }
        if w.iter().all(|&x| x <= 0.0) {
            return Err(WeightsError::AllZero);
        }
        Ok(Weights(w))
    }

    pub fn uniform() -> Weights {
        Weights([0.25; 4])
    }

    /// Parse `S,H,Se,C` (e.g. "0.34,0.40,0.18,0.08").
    pub fn parse_csv(s: &str) -> Result<Weights, WeightsError> {
        let parts: Vec<&str> = s.split(',').map(str::trim).collect();
        if parts.len() != 4 {
            return Err(WeightsError::WrongCount(parts.len()));
        }
        let mut raw = [0.0; 4];
        for (k, p) in parts.iter().enumerate() {
            raw[k] = p.parse::<f64>().map_err(|_| WeightsError::Unparsable {
                position: k + 1,
                text: p.to_string(),
            })?;
        }
        Weights::new(raw)
    }

    pub fn get(&self, c: Construct) -> f64 {
        self.0[c.index()]
    }

    pub fn as_array(&self) -> [f64; 4] {
        self.0
    }

    /// `{"spatial": .., "habitual": .., "semantic": .., "commonsense": ..}`
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "spatial": self.0[0], "habitual": self.0[1], "semantic": self.0[2], "commonsense": self.0[3],
        })
    }

    /// The construct with the largest weight (ties: canonical order).
    pub fn dominant(&self) -> Construct {
        let mut best = 0;
        for k in 1..4 {
            if self.0[k] > self.0[best] {
                best = k;
            }
        }
        Construct::ALL[best]
    }
}

impl fmt::Display for Weights {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "S {:.3}  H {:.3}  Se {:.3}  C {:.3}",
            self.0[0], self.0[1], self.0[2], self.0[3]
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalises_and_rejects_bad_weights() {
        let w = Weights::new([2.0, 2.0, 0.0, 0.0]).unwrap();
        assert_eq!(w.as_array(), [0.5, 0.5, 0.0, 0.0]);
        assert_eq!(
            Weights::new([f64::NAN, 1.0, 1.0, 1.0]),
            Err(WeightsError::NotANumber("spatial"))
        );
        assert!(matches!(
            Weights::new([1.0, -0.1, 1.0, 1.0]),
            Err(WeightsError::Negative("habitual", _))
        ));
        assert_eq!(Weights::new([0.0; 4]), Err(WeightsError::AllZero));
        assert_eq!(
            Weights::parse_csv("1,2,3"),
            Err(WeightsError::WrongCount(3))
        );
        assert!(matches!(
            Weights::parse_csv("1,x,3,4"),
            Err(WeightsError::Unparsable { position: 2, .. })
        ));
        assert_eq!(Weights::parse_csv("1,1,1,1").unwrap(), Weights::uniform());
        assert_eq!(
            Weights::parse_csv("1e308,1e308,1e308,1e308").unwrap(),
            Weights::uniform(),
            "huge weights normalise without overflowing"
        );
        let w = Weights::parse_csv("1e308,1e308,1,1").unwrap().as_array();
        assert!(
            (w[0] - 0.5).abs() < 1e-12 && (w[1] - 0.5).abs() < 1e-12,
            "{w:?}"
        );
        assert_eq!(
            Weights::parse_csv("1e309,1,1,1"),
            Err(WeightsError::NotANumber("spatial"))
        );
        let tiny = Weights::new([5e-324, 0.0, 0.0, 5e-324]).unwrap().as_array();
        assert_eq!(tiny, [0.5, 0.0, 0.0, 0.5]);
        let e = Weights::new([-1e308, 1.0, 1.0, 1.0])
            .unwrap_err()
            .to_string();
        assert!(e.len() < 80, "a huge number prints short: {e}");
        assert_eq!(
            Weights::new([0.37, 0.29, 0.17, 0.17]).unwrap().dominant(),
            Construct::Spatial
        );
    }
}
