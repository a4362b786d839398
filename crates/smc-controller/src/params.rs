//! The tunable vector of the ANS controller: every parameter an optimiser may change, named,
//! bounded, with defaults, and loadable from TOML under the same names.
//!
//! Per DOF j ∈ {x, y, z, phi, theta, psi} there are six parameters
//! (`docs/controllers.md#the-tunable-vector`):
//! the sliding-surface slope c_j (paper eq. (9)), the four constants A_j, H_j, K_j, B_j that build
//! the
//! super-twisting gains (paper eqs. (17)–(18)), and the RBF learning rate γ_j (the paper leaves it
//! unspecified). The vector is DOF-major: [c_x, a_x, h_x, k_x, b_x, gamma_x, c_y, …].

use crate::AnsError;
use auv_core::{DOF_NAMES, OutOfBounds, WrongLength};

/// Parameters per DOF.
pub const PER_DOF: usize = 6;
/// Length of the tunable vector.
pub const N_PARAMS: usize = 6 * PER_DOF;

/// The names of one DOF's parameters, in vector order.
pub const PARAM_STEMS: [&str; PER_DOF] = ["c", "a", "h", "k", "b", "gamma"];

pub use auv_core::{Encoding, ParamBound};

/// Bounds of [c, A, H, K, B, γ] (`docs/controllers.md#the-tunable-vector`).
pub const BOUNDS: [ParamBound; PER_DOF] = [
    ParamBound {
        lower: 0.2,
        upper: 5.0,
        encoding: Encoding::Linear,
    },
    ParamBound {
        lower: 0.01,
        upper: 50.0,
        encoding: Encoding::Log10,
    },
    ParamBound {
        lower: 0.05,
        upper: 2.0,
        encoding: Encoding::Log10,
    },
    ParamBound {
        lower: 0.0,
        upper: 20.0,
        encoding: Encoding::Linear,
    },
    ParamBound {
        lower: 0.05,
        upper: 20.0,
        encoding: Encoding::Log10,
    },
    ParamBound {
        lower: 0.1,
        upper: 500.0,
        encoding: Encoding::Log10,
    },
];

/// One DOF's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DofParams {
    /// Sliding-surface slope c_j (1/s), paper eq. (9).
    pub c: f64,
    /// A_j of paper eq. (17) (margin).
    pub a: f64,
    /// H_j of paper eqs. (17)–(18).
    pub h: f64,
    /// K_j of paper eq. (17) (bound on the perturbation's rate).
    pub k: f64,
    /// B_j of paper eqs. (17)–(18).
    pub b: f64,
    /// RBF learning rate γ_j (`docs/controllers.md#weight-adaptation`).
    pub gamma: f64,
}

impl DofParams {
    fn as_array(&self) -> [f64; PER_DOF] {
        [self.c, self.a, self.h, self.k, self.b, self.gamma]
    }
    fn from_array(v: [f64; PER_DOF]) -> Self {
        Self {
            c: v[0],
            a: v[1],
            h: v[2],
            k: v[3],
            b: v[4],
            gamma: v[5],
        }
    }
}

/// The full tunable vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnsParams {
    /// Per DOF, in the order x, y, z, φ, θ, ψ.
    pub dof: [DofParams; 6],
}

/// The embedded default parameters: ANS tuned by IGWO (ANSIGWO), the file `data/ans-igwo.toml`
/// exactly as `auvlab tune` wrote it, with the command that produced it (`command`) and its
/// closed-loop cost on the tuning case (`cost`, `[settings]`). Regenerate it with that command.
pub const TUNED_TOML: &str = include_str!("../data/ans-igwo.toml");

impl Default for AnsParams {
    /// The embedded IGWO-tuned parameters ([`TUNED_TOML`]); [`AnsParams::hand_set`] gives the
    /// hand-set ones the tuner starts from.
    fn default() -> Self {
        static TUNED: std::sync::LazyLock<AnsParams> = std::sync::LazyLock::new(|| {
            // The embedded file is checked by this crate's tests; it cannot fail at run time.
            let hand = AnsParams::hand_set();
            toml::from_str::<toml::Table>(TUNED_TOML)
                .map_err(AnsError::from)
                .and_then(|t| AnsParams::from_table_over(&t, &hand))
                .unwrap_or(hand)
        });
        *TUNED
    }
}

impl AnsParams {
    /// The hand-set values that track all three references of the paper on the default
    /// vehicle (docs/controllers.md explains how they were chosen and what was measured);
    /// the tuner's warm start.
    pub fn hand_set() -> Self {
        let trans = DofParams {
            c: 1.5,
            a: 2.0,
            h: 0.5,
            k: 2.0,
            b: 2.0,
            gamma: 300.0,
        };
        let rot = DofParams {
            c: 2.0,
            a: 5.0,
            h: 0.5,
            k: 2.0,
            b: 2.0,
            gamma: 300.0,
        };
        Self {
            dof: [trans, trans, trans, rot, rot, rot],
        }
    }
}

impl AnsParams {
    /// The parameter names in vector order (`c_x`, `a_x`, …, `gamma_psi`).
    pub fn names() -> Vec<String> {
        DOF_NAMES
            .iter()
            .flat_map(|d| PARAM_STEMS.iter().map(move |s| format!("{s}_{d}")))
            .collect()
    }

    /// Bounds (values, not encoded), in vector order.
    pub fn bounds() -> [ParamBound; N_PARAMS] {
        std::array::from_fn(|i| BOUNDS[i % PER_DOF])
    }

    /// The values in vector order.
    pub fn to_vector(&self) -> [f64; N_PARAMS] {
        std::array::from_fn(|i| self.dof[i / PER_DOF].as_array()[i % PER_DOF])
    }

    /// From values in vector order, checked against the bounds.
    pub fn from_vector(v: &[f64]) -> Result<Self, AnsError> {
        if v.len() != N_PARAMS {
            return Err(WrongLength::new("params", N_PARAMS, v.len()).into());
        }
        let names = Self::names();
        let bounds = Self::bounds();
        for i in 0..N_PARAMS {
            let (x, b) = (v[i], bounds[i]);
            if !(x.is_finite() && x >= b.lower && x <= b.upper) {
                return Err(OutOfBounds::new(names[i].clone(), x, b.lower, b.upper).into());
            }
        }
        Ok(Self {
            dof: std::array::from_fn(|j| {
                DofParams::from_array(std::array::from_fn(|k| v[j * PER_DOF + k]))
            }),
        })
    }

    /// Bounds of the encoded vector the optimiser searches (log₁₀ where [`Encoding::Log10`]).
    pub fn encoded_bounds() -> [(f64, f64); N_PARAMS] {
        Self::bounds().map(|b| match b.encoding {
            Encoding::Linear => (b.lower, b.upper),
            Encoding::Log10 => (b.lower.log10(), b.upper.log10()),
        })
    }

    /// The encoded vector.
    pub fn encode(&self) -> [f64; N_PARAMS] {
        let v = self.to_vector();
        let b = Self::bounds();
        std::array::from_fn(|i| match b[i].encoding {
            Encoding::Linear => v[i],
            Encoding::Log10 => v[i].log10(),
        })
    }

    /// Decodes an optimiser's vector (clamping round-off at the bounds), then checks it.
    pub fn decode(x: &[f64]) -> Result<Self, AnsError> {
        if x.len() != N_PARAMS {
            return Err(WrongLength::new("params", N_PARAMS, x.len()).into());
        }
        let b = Self::bounds();
        let v: Vec<f64> = (0..N_PARAMS)
            .map(|i| {
                let raw = match b[i].encoding {
                    Encoding::Linear => x[i],
                    Encoding::Log10 => 10f64.powf(x[i]),
                };
                if raw.is_finite() {
                    raw.clamp(b[i].lower, b[i].upper)
                } else {
                    raw
                }
            })
            .collect();
        Self::from_vector(&v)
    }

    /// Reads parameters from TOML text: top-level keys with the names of [`AnsParams::names`];
    /// a key that is absent keeps its default. The metadata keys written by `auvlab tune`
    /// (`cost`, `controller`, `command`, and the tables `settings`, `tuning`, `history`) are
    /// ignored; any other key is an error naming it.
    pub fn from_toml_str(text: &str) -> Result<Self, AnsError> {
        let table: toml::Table = toml::from_str(text)?;
        Self::from_table(&table)
    }

    /// As [`AnsParams::from_toml_str`], from a parsed table.
    pub fn from_table(table: &toml::Table) -> Result<Self, AnsError> {
        Self::from_table_over(table, &Self::default())
    }

    /// As [`AnsParams::from_table`], with absent keys taken from `base`.
    pub fn from_table_over(table: &toml::Table, base: &Self) -> Result<Self, AnsError> {
        let meta = auv_core::PARAMS_FILE_METADATA_KEYS;
        let names = Self::names();
        let mut v = base.to_vector();
        for (key, value) in table {
            if meta.contains(&key.as_str()) {
                continue;
            }
            let Some(i) = names.iter().position(|n| n == key) else {
                return Err(AnsError::ParamsFile(format!(
                    "unknown parameter `{key}`; the ANS parameters are {}",
                    names.join(", ")
                )));
            };
            v[i] = match value {
                toml::Value::Float(f) => *f,
                toml::Value::Integer(n) => *n as f64,
                other => {
                    return Err(AnsError::ParamsFile(format!(
                        "parameter `{key}` must be a number, got {}",
                        other.type_str()
                    )));
                }
            };
        }
        Self::from_vector(&v)
    }

    /// The parameters as a TOML table (every name, vector order).
    pub fn to_table(&self) -> toml::Table {
        Self::names()
            .into_iter()
            .zip(self.to_vector())
            .map(|(n, v)| (n, toml::Value::Float(v)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vector_round_trips_and_names_are_unique() {
        let p = AnsParams::default();
        assert_eq!(AnsParams::from_vector(&p.to_vector()).unwrap(), p);
        let q = AnsParams::decode(&p.encode()).unwrap();
        for (a, b) in q.to_vector().iter().zip(p.to_vector()) {
            assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0));
        }
        let names = AnsParams::names();
        assert_eq!(names.len(), N_PARAMS);
        assert_eq!(names[0], "c_x");
        assert_eq!(names[N_PARAMS - 1], "gamma_psi");
        let mut sorted = names.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), N_PARAMS);
        let d = AnsParams::default().to_vector();
        for (i, b) in AnsParams::bounds().iter().enumerate() {
            assert!(
                d[i] >= b.lower && d[i] <= b.upper,
                "default {} out of bounds",
                names[i]
            );
        }
    }

    #[test]
    fn the_embedded_tuned_file_is_valid_and_records_its_command() {
        let t: toml::Table = toml::from_str(TUNED_TOML).unwrap();
        for n in AnsParams::names() {
            assert!(t.contains_key(&n), "the embedded file lacks {n}");
        }
        let p = AnsParams::from_table_over(&t, &AnsParams::hand_set()).unwrap();
        assert_eq!(AnsParams::default(), p);
        assert_ne!(p, AnsParams::hand_set());
        assert_eq!(t["controller"].as_str(), Some("ans"));
        assert!(
            t["command"]
                .as_str()
                .unwrap()
                .starts_with("auvlab tune --controller ans")
        );
        assert!(t["cost"].as_float().unwrap().is_finite());
    }

    #[test]
    fn toml_files_use_the_names_and_are_checked() {
        let p = AnsParams::from_toml_str(
            "c_x = 2.5\ngamma_psi = 100\ncost = 12.0\n[settings]\nx = 1\n",
        )
        .unwrap();
        assert_eq!(p.dof[0].c, 2.5);
        assert_eq!(p.dof[5].gamma, 100.0);
        assert_eq!(p.dof[1], AnsParams::default().dof[1]);
        let e = AnsParams::from_toml_str("c_x = 9.0")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("c_x") && e.contains("0.2") && e.contains('5'),
            "{e}"
        );
        let e = AnsParams::from_toml_str("cx = 1.0")
            .unwrap_err()
            .to_string();
        assert!(e.contains("cx"), "{e}");
        let e = AnsParams::from_toml_str("a_y = \"big\"")
            .unwrap_err()
            .to_string();
        assert!(e.contains("a_y"), "{e}");
        let e = AnsParams::from_vector(&[f64::NAN; N_PARAMS])
            .unwrap_err()
            .to_string();
        assert!(e.contains("c_x"), "{e}");
        let text = toml::to_string(&p.to_table()).unwrap();
        assert_eq!(AnsParams::from_toml_str(&text).unwrap(), p);
    }
}
