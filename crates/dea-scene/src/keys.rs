//! The scene's numeric keys by path (`actuator.frame_radius`, `damping.polynomial[1]`): what a
//! study sweeps and what a study's `set` table overrides.

use crate::SceneError;
use crate::scene::{DampingTable, DriveTable, Scene};

/// Every numeric key path a study may name, apart from the elements of
/// `damping.polynomial`, which are `damping.polynomial[0]`, `damping.polynomial[1]`, …, and
/// the fields of the Maxwell branches, `material.branch[0].shear_modulus`, ….
pub const NUMERIC_KEYS: [&str; 26] = [
    "actuator.block_radius",
    "actuator.frame_radius",
    "actuator.support_length",
    "actuator.thickness",
    "actuator.active_prestretch",
    "actuator.passive_prestretch",
    "actuator.mass",
    "material.shear_modulus",
    "material.limiting_stretch",
    "material.relative_permittivity",
    "material.breakdown_strength",
    "material.breakdown_exponent",
    "damping.coefficient",
    "drive.bias",
    "drive.amplitude",
    "drive.frequency",
    "solver.rtol",
    "solver.atol",
    "solver.tolerance",
    "circuit.series_resistance",
    "circuit.leakage_resistance",
    "circuit.current_limit",
    "damping.polynomial[i]",
    "material.branch[i].shear_modulus",
    "material.branch[i].limiting_stretch",
    "material.branch[i].relaxation_time",
];

/// The index and field of `material.branch[i].FIELD`.
fn branch_key(key: &str) -> Option<(usize, &str)> {
    let rest = key.strip_prefix("material.branch[")?;
    let (i, field) = rest.split_once("].")?;
    let field = match field {
        "shear_modulus" | "limiting_stretch" | "relaxation_time" => field,
        _ => return None,
    };
    Some((i.parse().ok()?, field))
}

fn no_branch(key: &str, len: usize) -> SceneError {
    SceneError::invalid(
        "key",
        format!("{key:?}"),
        format!("a field of one of the film's {len} branches (material.branch)"),
    )
}

fn unknown(key: &str) -> SceneError {
    SceneError::invalid(
        "key",
        format!("{key:?}"),
        format!("a numeric key of the scene, one of {:?}", &NUMERIC_KEYS[..]),
    )
}

/// The index of `damping.polynomial[i]`.
fn polynomial_index(key: &str) -> Option<usize> {
    key.strip_prefix("damping.polynomial[")?
        .strip_suffix(']')?
        .parse()
        .ok()
}

impl Scene {
    /// Whether `key` names a numeric key of this scene that [`Scene::set`] can change.
    pub fn check_key(&self, key: &str) -> Result<(), SceneError> {
        let mut probe = self.clone();
        let value = probe.get(key)?;
        probe.set(key, value.unwrap_or(1.0))
    }

    /// [`Scene::check_key`], with an unknown key named as the value of `at` (`parameters`,
    /// `vary`): the list it was given in.
    pub fn check_key_in(&self, key: &str, at: &str) -> Result<(), SceneError> {
        self.check_key(key).map_err(|e| match e {
            SceneError::Invalid {
                key: k,
                value,
                requirement,
            } if k == "key" => SceneError::Invalid {
                key: at.to_string(),
                value,
                requirement,
            },
            other => other,
        })
    }

    /// The value at `key`, or `None` where the scene leaves it to a preset or a default (a
    /// material field under a preset, an absent drive field).
    pub fn get(&self, key: &str) -> Result<Option<f64>, SceneError> {
        let g = &self.actuator.geometry;
        let m = &self.material;
        let d = self.drive.unwrap_or_default();
        Ok(match key {
            "actuator.block_radius" => Some(g.block_radius),
            "actuator.frame_radius" => Some(g.frame_radius),
            "actuator.support_length" => Some(g.support_length),
            "actuator.thickness" => Some(g.thickness),
            "actuator.active_prestretch" => Some(g.active_prestretch),
            "actuator.passive_prestretch" => Some(g.passive_prestretch),
            "actuator.mass" => self.actuator.mass,
            "material.shear_modulus" => m.shear_modulus,
            "material.limiting_stretch" => m.limiting_stretch,
            "material.relative_permittivity" => m.relative_permittivity,
            "material.breakdown_strength" => m.breakdown_strength,
            "material.breakdown_exponent" => m.breakdown_exponent,
            "damping.coefficient" => self.damping.as_ref().and_then(|t| t.coefficient),
            "drive.bias" => d.bias,
            "drive.amplitude" => d.amplitude,
            "drive.frequency" => d.frequency,
            "solver.rtol" => Some(self.solver.unwrap_or_default().options().rtol),
            "solver.atol" => Some(self.solver.unwrap_or_default().options().atol),
            "solver.tolerance" => self.solver.unwrap_or_default().tolerance,
            "circuit.series_resistance" => self.circuit.and_then(|c| c.series_resistance),
            "circuit.leakage_resistance" => self.circuit.and_then(|c| c.leakage_resistance),
            "circuit.current_limit" => self.circuit.and_then(|c| c.current_limit),
            _ if branch_key(key).is_some() => {
                let (i, field) = branch_key(key).unwrap_or_default();
                let tables = self.branch_tables();
                let b = tables.get(i).ok_or_else(|| no_branch(key, tables.len()))?;
                match field {
                    "shear_modulus" => b.shear_modulus,
                    "limiting_stretch" => b.limiting_stretch,
                    _ => b.relaxation_time,
                }
            }
            _ => match polynomial_index(key) {
                Some(i) => {
                    let c = self.damping.as_ref().and_then(|t| t.polynomial.as_ref());
                    match c.and_then(|c| c.get(i)) {
                        Some(&v) => Some(v),
                        None => return Err(no_coefficient(key, c.map_or(0, Vec::len))),
                    }
                }
                None => return Err(unknown(key)),
            },
        })
    }

    /// Sets `key` to `value`. Setting `damping.coefficient` makes the damping constant (it
    /// replaces a polynomial); `damping.polynomial[i]` must name a coefficient the scene has.
    /// The value is checked when the scene's parts are built, so an invalid design is an error
    /// of the analysis at that point, not here.
    pub fn set(&mut self, key: &str, value: f64) -> Result<(), SceneError> {
        let g = &mut self.actuator.geometry;
        let m = &mut self.material;
        let drive = || DriveTable::default();
        match key {
            "actuator.block_radius" => g.block_radius = value,
            "actuator.frame_radius" => g.frame_radius = value,
            "actuator.support_length" => g.support_length = value,
            "actuator.thickness" => g.thickness = value,
            "actuator.active_prestretch" => g.active_prestretch = value,
            "actuator.passive_prestretch" => g.passive_prestretch = value,
            "actuator.mass" => self.actuator.mass = Some(value),
            "material.shear_modulus" => m.shear_modulus = Some(value),
            "material.limiting_stretch" => m.limiting_stretch = Some(value),
            "material.relative_permittivity" => m.relative_permittivity = Some(value),
            "material.breakdown_strength" => m.breakdown_strength = Some(value),
            "material.breakdown_exponent" => m.breakdown_exponent = Some(value),
            "damping.coefficient" => {
                self.damping = Some(DampingTable {
                    coefficient: Some(value),
                    polynomial: None,
                });
            }
            "drive.bias" => self.drive.get_or_insert_with(drive).bias = Some(value),
            "drive.amplitude" => self.drive.get_or_insert_with(drive).amplitude = Some(value),
            "drive.frequency" => self.drive.get_or_insert_with(drive).frequency = Some(value),
            "solver.rtol" => self.solver.get_or_insert_with(Default::default).rtol = Some(value),
            "solver.atol" => self.solver.get_or_insert_with(Default::default).atol = Some(value),
            "solver.tolerance" => {
                self.solver.get_or_insert_with(Default::default).tolerance = Some(value);
            }
            "circuit.series_resistance" => {
                self.circuit
                    .get_or_insert_with(Default::default)
                    .series_resistance = Some(value);
            }
            "circuit.leakage_resistance" => {
                self.circuit
                    .get_or_insert_with(Default::default)
                    .leakage_resistance = Some(value);
            }
            "circuit.current_limit" => {
                self.circuit
                    .get_or_insert_with(Default::default)
                    .current_limit = Some(value);
            }
            _ if branch_key(key).is_some() => {
                let (i, field) = branch_key(key).unwrap_or_default();
                // A preset's branches become the scene's own, so that one can be changed.
                let mut tables = self.branch_tables();
                let n = tables.len();
                let b = tables.get_mut(i).ok_or_else(|| no_branch(key, n))?;
                match field {
                    "shear_modulus" => b.shear_modulus = Some(value),
                    "limiting_stretch" => b.limiting_stretch = Some(value),
                    _ => b.relaxation_time = Some(value),
                }
                self.material.branches = tables;
            }
            _ => {
                let i = polynomial_index(key).ok_or_else(|| unknown(key))?;
                let c = self.damping.as_mut().and_then(|t| t.polynomial.as_mut());
                let n = c.as_ref().map_or(0, |c| c.len());
                match c.and_then(|c| c.get_mut(i)) {
                    Some(slot) => *slot = value,
                    None => return Err(no_coefficient(key, n)),
                }
            }
        }
        Ok(())
    }
}

impl Scene {
    /// Sets `key` to a study's `set` value: a number ([`Scene::set`]), or the list of
    /// `damping.polynomial`, which makes the damping that polynomial.
    pub fn apply(&mut self, key: &str, value: &crate::study::Setting) -> Result<(), SceneError> {
        match value {
            crate::study::Setting::Number(x) => self.set(key, *x),
            crate::study::Setting::List(c) if key == "damping.polynomial" => {
                self.damping = Some(DampingTable {
                    coefficient: None,
                    polynomial: Some(c.clone()),
                });
                Ok(())
            }
            crate::study::Setting::List(_) => Err(SceneError::invalid(
                "key",
                format!("{key:?}"),
                "a number (only damping.polynomial takes a list)",
            )),
        }
    }
}

fn no_coefficient(key: &str, len: usize) -> SceneError {
    SceneError::invalid(
        "key",
        format!("{key:?}"),
        format!("an element of damping.polynomial, which has {len} coefficients"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_named_key_reads_and_writes_itself() {
        let mut s = Scene::paper();
        s.damping = Some(DampingTable {
            coefficient: None,
            polynomial: Some(vec![1.0, 2.0, 3.0]),
        });
        for key in NUMERIC_KEYS
            .iter()
            .filter(|k| !k.contains("[i]") && **k != "damping.coefficient")
            .chain(&["damping.polynomial[2]"])
        {
            s.set(key, 0.125).unwrap();
            assert_eq!(s.get(key).unwrap(), Some(0.125), "{key}");
        }
        s.set("damping.coefficient", 0.5).unwrap();
        assert_eq!(s.damping().unwrap(), dea_dynamics::Damping::Constant(0.5));
    }

    #[test]
    fn unknown_keys_and_missing_coefficients_are_named() {
        let mut s = Scene::paper();
        for key in ["actuator.colour", "damping.polynomial[0]", "material", ""] {
            let e = s.set(key, 1.0).unwrap_err().to_string();
            assert!(e.contains(&format!("{key:?}")), "{e}");
        }
    }
}
