//! Vehicle parameters: Prestero's REMUS 100 coefficient set, with his names.
//!
//! The embedded default is Prestero (2001) as collected in `data/remus-prestero.toml` (sources
//! and doubtful values: `docs/model.md`). A user can load another vehicle file with the same
//! keys: every key is required and no unknown key is accepted, so a typo never falls back
//! silently to a default.

use crate::DynamicsError;
use serde::{Deserialize, Serialize};

/// The embedded default vehicle file (Prestero's REMUS 100).
pub const PRESTERO_REMUS_TOML: &str = include_str!("../data/remus-prestero.toml");

/// The embedded variant of [`PRESTERO_REMUS_TOML`] with the symmetric cross-flow drag
/// Y_v|v| = −131 kg/m (= Z_w|w|) instead of the thesis table's −1310, believed to be a typo
/// (`docs/model.md`). Every other coefficient is the default's.
pub const PRESTERO_YVV131_TOML: &str = include_str!("../data/remus-prestero-yvv131.toml");

/// Names accepted by [`RemusParams::by_name`] (and `--vehicle NAME`), with the embedded file
/// each selects: `prestero` (the default, Y_v|v| = −1310) and `prestero-yvv131` (Y_v|v| = −131).
pub const VEHICLE_NAMES: [(&str, &str); 2] = [
    ("prestero", PRESTERO_REMUS_TOML),
    ("prestero-yvv131", PRESTERO_YVV131_TOML),
];

/// Every coefficient of Prestero's REMUS model, SI units, angles in radians.
///
/// Body-frame origin at the centre of buoyancy; x forward, y starboard, z down. Each
/// hydrodynamic coefficient multiplies the product named by its subscript in the force sums
/// (for example `yuudr` · u²δr); added-mass (dotted) coefficients enter the mass matrix M_s of
/// the paper's eq. (A.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RemusParams {
    /// Human-readable vehicle name.
    pub name: String,
    /// Gravitational acceleration g (m/s²).
    pub g: f64,
    /// Water density ρ (kg/m³).
    pub rho: f64,
    /// Weight W (N).
    pub weight: f64,
    /// Buoyancy B (N).
    pub buoyancy: f64,
    /// Mass m (kg); Prestero: W/g.
    pub mass: f64,
    /// Hull length L (m).
    pub length: f64,
    /// Maximum hull diameter d (m).
    pub diameter: f64,
    /// Frontal area A_f (m²).
    pub af: f64,
    /// Centre of buoyancy measured from the nose (m); informational.
    pub xcb_nose: f64,
    /// Centre of gravity x_g relative to the body origin (m).
    pub xg: f64,
    /// Centre of gravity y_g (m).
    pub yg: f64,
    /// Centre of gravity z_g (m).
    pub zg: f64,
    /// Centre of buoyancy x_b relative to the body origin (m).
    pub xb: f64,
    /// Centre of buoyancy y_b (m).
    pub yb: f64,
    /// Centre of buoyancy z_b (m).
    pub zb: f64,
    /// Moment of inertia I_xx about the origin (kg·m²).
    pub ixx: f64,
    /// Moment of inertia I_yy (kg·m²).
    pub iyy: f64,
    /// Moment of inertia I_zz (kg·m²).
    pub izz: f64,
    /// Product of inertia I_xy (kg·m²).
    pub ixy: f64,
    /// Product of inertia I_xz (kg·m²).
    pub ixz: f64,
    /// Product of inertia I_yz (kg·m²).
    pub iyz: f64,
    /// X_{u|u|}: axial drag (kg/m).
    pub xuu: f64,
    /// X_u̇: surge added mass (kg).
    pub xudot: f64,
    /// X_wq: added-mass cross term (kg/rad).
    pub xwq: f64,
    /// X_qq: added-mass cross term (kg·m/rad).
    pub xqq: f64,
    /// X_vr: added-mass cross term (kg/rad).
    pub xvr: f64,
    /// X_rr: added-mass cross term (kg·m/rad).
    pub xrr: f64,
    /// X_prop: constant propeller thrust (N).
    pub xprop: f64,
    /// Y_{v|v|}: sway cross-flow drag (kg/m).
    pub yvv: f64,
    /// Y_{r|r|}: cross-flow drag (kg·m/rad²).
    pub yrr: f64,
    /// Y_uv: body and fin lift (kg/m).
    pub yuv: f64,
    /// Y_v̇: sway added mass (kg).
    pub yvdot: f64,
    /// Y_ṙ: added mass (kg·m/rad).
    pub yrdot: f64,
    /// Y_ur: added-mass cross term and fin lift (kg/rad).
    pub yur: f64,
    /// Y_wp: added-mass cross term (kg/rad).
    pub ywp: f64,
    /// Y_pq: added-mass cross term (kg·m/rad).
    pub ypq: f64,
    /// Y_{uuδr}: rudder lift force (kg/(m·rad)).
    pub yuudr: f64,
    /// Z_{w|w|}: heave cross-flow drag (kg/m).
    pub zww: f64,
    /// Z_{q|q|}: cross-flow drag (kg·m/rad²).
    pub zqq: f64,
    /// Z_uw: body and fin lift (kg/m).
    pub zuw: f64,
    /// Z_ẇ: heave added mass (kg).
    pub zwdot: f64,
    /// Z_q̇: added mass (kg·m/rad).
    pub zqdot: f64,
    /// Z_uq: added-mass cross term and fin lift (kg/rad).
    pub zuq: f64,
    /// Z_vp: added-mass cross term (kg/rad).
    pub zvp: f64,
    /// Z_rp: added-mass cross term (kg/rad).
    pub zrp: f64,
    /// Z_{uuδs}: stern-plane lift force (kg/(m·rad)).
    pub zuuds: f64,
    /// K_{p|p|}: rolling drag (kg·m²/rad²).
    pub kpp: f64,
    /// K_ṗ: roll added mass (kg·m²/rad).
    pub kpdot: f64,
    /// K_prop: propeller torque (N·m).
    pub kprop: f64,
    /// M_{w|w|}: cross-flow drag (kg).
    pub mww: f64,
    /// M_{q|q|}: cross-flow drag (kg·m²/rad²).
    pub mqq: f64,
    /// M_uw: body and fin lift and Munk moment (kg).
    pub muw: f64,
    /// M_ẇ: added mass (kg·m).
    pub mwdot: f64,
    /// M_q̇: pitch added mass (kg·m²/rad).
    pub mqdot: f64,
    /// M_uq: added-mass cross term and fin lift (kg·m/rad).
    pub muq: f64,
    /// M_vp: added-mass cross term (kg·m/rad).
    pub mvp: f64,
    /// M_rp: added-mass cross term (kg·m²/rad²).
    pub mrp: f64,
    /// M_{uuδs}: stern-plane moment (kg/rad).
    pub muuds: f64,
    /// N_{v|v|}: cross-flow drag (kg).
    pub nvv: f64,
    /// N_{r|r|}: cross-flow drag (kg·m²/rad²).
    pub nrr: f64,
    /// N_uv: body and fin lift and Munk moment (kg).
    pub nuv: f64,
    /// N_v̇: added mass (kg·m).
    pub nvdot: f64,
    /// N_ṙ: yaw added mass (kg·m²/rad).
    pub nrdot: f64,
    /// N_ur: added-mass cross term and fin lift (kg·m/rad).
    pub nur: f64,
    /// N_wp: added-mass cross term (kg·m/rad).
    pub nwp: f64,
    /// N_pq: added-mass cross term (kg·m²/rad²).
    pub npq: f64,
    /// N_{uuδr}: rudder moment (kg/rad).
    pub nuudr: f64,
    /// Fin planform area, each fin (m²).
    pub s_fin: f64,
    /// Fin post axial position relative to the origin (m).
    pub x_fin: f64,
    /// Fin lift slope (1/rad).
    pub cl_alpha: f64,
    /// Fin deflection limit, rudder and stern plane (rad).
    pub delta_max: f64,
}

/// The fields [`RemusParams::validate`] requires positive, in the order of
/// [`RemusParams::numeric_fields`].
const POSITIVE: [&str; 13] = [
    "g",
    "rho",
    "weight",
    "buoyancy",
    "mass",
    "length",
    "diameter",
    "af",
    "ixx",
    "iyy",
    "izz",
    "s_fin",
    "delta_max",
];

impl RemusParams {
    /// Prestero's REMUS 100 (the embedded default).
    pub fn prestero() -> Self {
        Self::from_toml_str(PRESTERO_REMUS_TOML).expect("embedded vehicle file is valid")
    }

    /// The embedded vehicle called `name` (one of [`VEHICLE_NAMES`]); any other name is a
    /// [`DynamicsError::UnknownVehicle`] that lists the allowed ones.
    pub fn by_name(name: &str) -> Result<Self, DynamicsError> {
        match VEHICLE_NAMES.iter().find(|(n, _)| *n == name) {
            Some((_, text)) => Self::from_toml_str(text),
            None => Err(DynamicsError::UnknownVehicle {
                name: name.to_string(),
                allowed: VEHICLE_NAMES
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", "),
            }),
        }
    }

    /// Parses and validates a vehicle file.
    pub fn from_toml_str(text: &str) -> Result<Self, DynamicsError> {
        let p: RemusParams = toml::from_str(text)?;
        p.validate()?;
        Ok(p)
    }

    /// Reads, parses and validates a vehicle file from disk.
    pub fn from_file(path: &std::path::Path) -> Result<Self, DynamicsError> {
        let text = std::fs::read_to_string(path).map_err(|e| DynamicsError::VehicleFileRead {
            path: path.to_path_buf(),
            cause: std::sync::Arc::new(e),
        })?;
        Self::from_toml_str(&text).map_err(|e| DynamicsError::InFile {
            path: path.to_path_buf(),
            cause: Box::new(e),
        })
    }

    /// All numeric fields with their names, in file order.
    pub fn numeric_fields(&self) -> [(&'static str, f64); 71] {
        [
            ("g", self.g),
            ("rho", self.rho),
            ("weight", self.weight),
            ("buoyancy", self.buoyancy),
            ("mass", self.mass),
            ("length", self.length),
            ("diameter", self.diameter),
            ("af", self.af),
            ("xcb_nose", self.xcb_nose),
            ("xg", self.xg),
            ("yg", self.yg),
            ("zg", self.zg),
            ("xb", self.xb),
            ("yb", self.yb),
            ("zb", self.zb),
            ("ixx", self.ixx),
            ("iyy", self.iyy),
            ("izz", self.izz),
            ("ixy", self.ixy),
            ("ixz", self.ixz),
            ("iyz", self.iyz),
            ("xuu", self.xuu),
            ("xudot", self.xudot),
            ("xwq", self.xwq),
            ("xqq", self.xqq),
            ("xvr", self.xvr),
            ("xrr", self.xrr),
            ("xprop", self.xprop),
            ("yvv", self.yvv),
            ("yrr", self.yrr),
            ("yuv", self.yuv),
            ("yvdot", self.yvdot),
            ("yrdot", self.yrdot),
            ("yur", self.yur),
            ("ywp", self.ywp),
            ("ypq", self.ypq),
            ("yuudr", self.yuudr),
            ("zww", self.zww),
            ("zqq", self.zqq),
            ("zuw", self.zuw),
            ("zwdot", self.zwdot),
            ("zqdot", self.zqdot),
            ("zuq", self.zuq),
            ("zvp", self.zvp),
            ("zrp", self.zrp),
            ("zuuds", self.zuuds),
            ("kpp", self.kpp),
            ("kpdot", self.kpdot),
            ("kprop", self.kprop),
            ("mww", self.mww),
            ("mqq", self.mqq),
            ("muw", self.muw),
            ("mwdot", self.mwdot),
            ("mqdot", self.mqdot),
            ("muq", self.muq),
            ("mvp", self.mvp),
            ("mrp", self.mrp),
            ("muuds", self.muuds),
            ("nvv", self.nvv),
            ("nrr", self.nrr),
            ("nuv", self.nuv),
            ("nvdot", self.nvdot),
            ("nrdot", self.nrdot),
            ("nur", self.nur),
            ("nwp", self.nwp),
            ("npq", self.npq),
            ("nuudr", self.nuudr),
            ("s_fin", self.s_fin),
            ("x_fin", self.x_fin),
            ("cl_alpha", self.cl_alpha),
            ("delta_max", self.delta_max),
        ]
    }

    /// Checks the physical rules: every value finite; g, ρ, W, B, m, L, d, A_f, the principal
    /// inertias, the fin area and the fin limit positive; the fin limit below π/2. The mass
    /// matrix's positive definiteness is checked when a model is built from the parameters.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        let fields = self.numeric_fields();
        for (name, v) in fields {
            if !v.is_finite() {
                return Err(DynamicsError::invalid(name, v, "must be finite"));
            }
        }
        for (name, v) in fields.into_iter().filter(|(n, _)| POSITIVE.contains(n)) {
            if v <= 0.0 {
                return Err(DynamicsError::invalid(name, v, "must be > 0"));
            }
        }
        if self.delta_max >= std::f64::consts::FRAC_PI_2 {
            return Err(DynamicsError::invalid(
                "delta_max",
                self.delta_max,
                "must be < pi/2 rad",
            ));
        }
        Ok(())
    }
}

impl Default for RemusParams {
    fn default() -> Self {
        Self::prestero()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positive_fields_are_numeric_fields_in_their_order() {
        let names: Vec<&str> = RemusParams::prestero()
            .numeric_fields()
            .iter()
            .map(|(n, _)| *n)
            .filter(|n| POSITIVE.contains(n))
            .collect();
        assert_eq!(names, POSITIVE);
    }
}
