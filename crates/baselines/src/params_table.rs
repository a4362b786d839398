//! The parts of a tunable parameter vector that every baseline shares: DOF-major names,
//! the bound check, and reading/writing a TOML parameter table (the same rules as
//! `smc_controller::AnsParams`: absent keys keep their defaults, the metadata keys of
//! [`auv_core::PARAMS_FILE_METADATA_KEYS`] are ignored, an unknown key or a non-number is an
//! error naming it).

use auv_core::{OutOfBounds, WrongLength};

use crate::BaselineError;
use auv_core::{DOF_NAMES, ParamBound};

/// DOF-major names `{stem}_{dof}` for the stems of one DOF (`lambda_x, k_x, …, gamma_psi`).
pub(crate) fn dof_major_names(stems: &[&str]) -> Vec<String> {
    DOF_NAMES
        .iter()
        .flat_map(|d| stems.iter().map(move |s| format!("{s}_{d}")))
        .collect()
}

/// Checks the length and every value against its bound; the error names the parameter and
/// its bounds.
pub(crate) fn check(
    values: &[f64],
    names: &[String],
    bounds: &[ParamBound],
) -> Result<(), BaselineError> {
    if values.len() != names.len() {
        return Err(WrongLength::new("params", names.len(), values.len()).into());
    }
    for ((&x, name), b) in values.iter().zip(names).zip(bounds) {
        if !b.contains(x) {
            return Err(OutOfBounds::new(name.clone(), x, b.lower, b.upper).into());
        }
    }
    Ok(())
}

/// Reads a parameter table into a vector that starts at `defaults` (vector order of
/// `names`); `controller` names the controller in error messages. Bounds are not checked
/// here (the caller's `from_vector` does).
pub(crate) fn read(
    table: &toml::Table,
    controller: &str,
    names: &[String],
    defaults: Vec<f64>,
) -> Result<Vec<f64>, BaselineError> {
    let mut v = defaults;
    for (key, value) in table {
        if auv_core::PARAMS_FILE_METADATA_KEYS.contains(&key.as_str()) {
            continue;
        }
        let Some(i) = names.iter().position(|n| n == key) else {
            return Err(BaselineError::ParamsFile(format!(
                "unknown parameter `{key}`; the {controller} parameters are {}",
                names.join(", ")
            )));
        };
        v[i] = match value {
            toml::Value::Float(f) => *f,
            toml::Value::Integer(n) => *n as f64,
            other => {
                return Err(BaselineError::ParamsFile(format!(
                    "parameter `{key}` must be a number, got {}",
                    other.type_str()
                )));
            }
        };
    }
    Ok(v)
}

/// Parses TOML text into a table.
pub(crate) fn parse(text: &str) -> Result<toml::Table, BaselineError> {
    toml::from_str(text).map_err(BaselineError::from)
}

/// Every parameter as a float entry, vector order.
pub(crate) fn write(names: Vec<String>, values: &[f64]) -> toml::Table {
    names
        .into_iter()
        .zip(values.iter().copied())
        .map(|(n, v)| (n, toml::Value::Float(v)))
        .collect()
}

/// Implements the shared parameter-vector API on a type with `dof: [$dof; 6]`, where `$dof`
/// has `const STEMS`, `const BOUNDS`, `fn to_array` and `fn from_array`.
macro_rules! impl_param_vector {
    ($ty:ident, $dof:ident, $controller:literal) => {
        impl $ty {
            /// Parameters per DOF.
            pub const PER_DOF: usize = $dof::STEMS.len();
            /// Length of the tunable vector (6 DOF × [`Self::PER_DOF`]).
            pub const N_PARAMS: usize = 6 * $dof::STEMS.len();

            /// The parameter names in vector order, DOF-major (`{stem}_{dof}`, DOF suffixes
            /// from [`auv_core::DOF_NAMES`]).
            pub fn names() -> Vec<String> {
                crate::params_table::dof_major_names(&$dof::STEMS)
            }

            /// Value bounds and encodings, in vector order.
            pub fn bounds() -> Vec<auv_core::ParamBound> {
                (0..Self::N_PARAMS)
                    .map(|i| $dof::BOUNDS[i % Self::PER_DOF])
                    .collect()
            }

            /// The values in vector order.
            pub fn to_vector(&self) -> Vec<f64> {
                self.dof.iter().flat_map(|d| d.to_array()).collect()
            }

            /// From values in vector order; every value must be finite and inside its bounds
            /// (the error names the parameter and its bounds).
            pub fn from_vector(v: &[f64]) -> Result<Self, crate::BaselineError> {
                crate::params_table::check(v, &Self::names(), &Self::bounds())?;
                Ok(Self {
                    dof: std::array::from_fn(|j| {
                        $dof::from_array(std::array::from_fn(|k| v[j * Self::PER_DOF + k]))
                    }),
                })
            }

            /// Reads a parsed parameter table: top-level keys named as [`Self::names`];
            /// an absent key keeps its default; the metadata keys of
            /// [`auv_core::PARAMS_FILE_METADATA_KEYS`] are ignored; any other key, a
            /// non-number or a value outside its bounds is an error naming it.
            pub fn from_table(table: &toml::Table) -> Result<Self, crate::BaselineError> {
                Self::from_table_over(table, &Self::default())
            }

            /// As [`Self::from_table`], with absent keys taken from `base`.
            pub fn from_table_over(
                table: &toml::Table,
                base: &Self,
            ) -> Result<Self, crate::BaselineError> {
                let v = crate::params_table::read(
                    table,
                    $controller,
                    &Self::names(),
                    base.to_vector(),
                )?;
                Self::from_vector(&v)
            }

            /// Every parameter as a TOML table (vector order).
            pub fn to_table(&self) -> toml::Table {
                crate::params_table::write(Self::names(), &self.to_vector())
            }

            /// As [`Self::from_table`], from TOML text.
            pub fn from_toml_str(text: &str) -> Result<Self, crate::BaselineError> {
                Self::from_table(&crate::params_table::parse(text)?)
            }
        }
    };
}

pub(crate) use impl_param_vector;
