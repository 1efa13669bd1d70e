//! # dea-geometry
//!
//! The kinematics of the push-pull actuator of Sun, Zhao & Zhang (Polymers 2023, 15, 1037):
//! two pre-stretched circular films on rigid frames of radius B, bonded at their centres to a
//! rigid block of radius A; the blocks are joined by a support of length L0, so the films form
//! two cones back to back. The active film's cone has height D, the passive film's L0 − D.
//!
//! Each film is modelled, as in the paper, as a straight-generator cone (an annulus of width
//! w = B − A at radius A) whose hoop stretch stays at the pre-stretch. Eqs. 5–6 (A1–A2):
//!
//! ```text
//! λa(r) = λa(p) √(1 + D²/w²)              sin θa = D / √(D² + w²)
//! λp(r) = λp(p) √(1 + (L0 − D)²/w²)        sin θp = (L0 − D) / √((L0 − D)² + w²)
//! ```
//!
//! so λr = λpre / cos θ. With s the cone height (D or L0 − D) and ℓ = √(s² + w²) the generator's
//! length, the derivatives in s are dλr/ds = λpre s / (w ℓ) and d sin θ/ds = w² / ℓ³.
//!
//! **This crate knows nothing of materials, voltages, time or ODE solvers.** The paper uses
//! B = 35 mm in its calculations although its text once calls 35 mm a diameter: see
//! docs/errata.md.
//!
//! ```
//! use dea_geometry::Geometry;
//! use approx::assert_relative_eq;
//! let g = Geometry::paper();
//! let active = g.active_cone(0.014)?;
//! // D = 14 mm over w = 20 mm: λr = 1.5 √(1 + 0.49).
//! assert_relative_eq!(active.radial_stretch, 1.5 * 1.49_f64.sqrt(), max_relative = 1e-14);
//! # Ok::<(), dea_geometry::GeometryError>(())
//! ```
//!
//! ## Features
//! - `proptest`: exports the module `strategies`, proptest strategies that draw valid
//!   geometries (and `extreme_geometry`, weighted towards the edges of the parameter space).

use dea_numerics::ParameterError;
use dea_numerics::check::{at_least, positive};
use serde::{Deserialize, Serialize};
use thiserror::Error;

#[cfg(feature = "proptest")]
pub mod strategies;

/// What can go wrong when building a geometry or evaluating the cones.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum GeometryError {
    /// A parameter is not finite or lies outside its valid range.
    /// Its name is as in the scene files' `[actuator]` table (`block_radius`, ...).
    #[error(transparent)]
    InvalidParameter(#[from] ParameterError),
    /// The block radius is not smaller than the frame radius, so there is no film between them.
    #[error("block_radius = {block_radius} must be smaller than frame_radius = {frame_radius}")]
    BlockLargerThanFrame {
        /// A, in m.
        block_radius: f64,
        /// B, in m.
        frame_radius: f64,
    },
    /// The block position lies outside the travel between the two frames.
    #[error("block position D = {position} m lies outside the travel [0, {support_length}] m")]
    PositionOutOfRange {
        /// D, in m.
        position: f64,
        /// L0, in m.
        support_length: f64,
    },
}

/// The design of a push-pull actuator, validated: 0 < A < B, L0 > 0, H0 > 0, pre-stretches ≥ 1,
/// all finite. Lengths in m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "GeometryParameters", into = "GeometryParameters")]
pub struct Geometry {
    block_radius: f64,
    frame_radius: f64,
    support_length: f64,
    thickness: f64,
    active_prestretch: f64,
    passive_prestretch: f64,
    /// 1/(B − A), which every cone needs (kept: a division in each ODE right-hand side).
    per_width: f64,
}

/// The unchecked fields of a [`Geometry`], named as in the scene files.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryParameters {
    /// A, the radius of the rigid block, in m.
    pub block_radius: f64,
    /// B, the inner radius of the frame as the paper's calculations use it, in m.
    pub frame_radius: f64,
    /// L0, the length of the support joining the two blocks, in m.
    pub support_length: f64,
    /// H0, the film thickness before pre-stretch, in m.
    pub thickness: f64,
    /// λa(p), the equal-biaxial pre-stretch of the active film.
    pub active_prestretch: f64,
    /// λp(p), the equal-biaxial pre-stretch of the passive film.
    pub passive_prestretch: f64,
}

impl TryFrom<GeometryParameters> for Geometry {
    type Error = GeometryError;
    fn try_from(p: GeometryParameters) -> Result<Self, GeometryError> {
        Geometry::new(p)
    }
}

impl From<Geometry> for GeometryParameters {
    fn from(g: Geometry) -> Self {
        Self {
            block_radius: g.block_radius,
            frame_radius: g.frame_radius,
            support_length: g.support_length,
            thickness: g.thickness,
            active_prestretch: g.active_prestretch,
            passive_prestretch: g.passive_prestretch,
        }
    }
}

/// The state of one film's cone at a given height.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cone {
    /// λr, the radial stretch (Eq. 5).
    pub radial_stretch: f64,
    /// λc, the hoop stretch, equal to the pre-stretch.
    pub hoop_stretch: f64,
    /// sin θ, the sine of the film's inclination to the frame plane (Eq. 6).
    pub sin_theta: f64,
    /// dλr/dD, in 1/m, with D the active cone's height (so negative for the passive film).
    pub d_radial_stretch: f64,
    /// d sin θ / dD, in 1/m (negative for the passive film).
    pub d_sin_theta: f64,
}

impl Geometry {
    /// A validated geometry. Each parameter must be finite; A > 0, B > A, L0 > 0, H0 > 0, and
    /// both pre-stretches ≥ 1.
    ///
    /// # Example
    /// ```
    /// use dea_geometry::{Geometry, GeometryError, GeometryParameters};
    /// use dea_numerics::ParameterError;
    /// let mut p: GeometryParameters = Geometry::paper().into();
    /// p.support_length = -0.01;
    /// assert!(matches!(
    ///     Geometry::new(p),
    ///     Err(GeometryError::InvalidParameter(ParameterError { name: "support_length", .. }))
    /// ));
    /// ```
    pub fn new(p: GeometryParameters) -> Result<Self, GeometryError> {
        const PRE: &str = "finite and at least 1 (a film cannot be pre-compressed)";
        let a = positive("block_radius", p.block_radius)?;
        let b = positive("frame_radius", p.frame_radius)?;
        if a >= b {
            return Err(GeometryError::BlockLargerThanFrame {
                block_radius: a,
                frame_radius: b,
            });
        }
        // B − A must itself be a positive number (it is not when A and B differ by less than
        // their rounding).
        if b - a <= 0.0 {
            return Err(ParameterError::new("frame_radius", b, "larger than block_radius").into());
        }
        Ok(Self::checked(GeometryParameters {
            block_radius: a,
            frame_radius: b,
            support_length: positive("support_length", p.support_length)?,
            thickness: positive("thickness", p.thickness)?,
            active_prestretch: at_least("active_prestretch", p.active_prestretch, 1.0, PRE)?,
            passive_prestretch: at_least("passive_prestretch", p.passive_prestretch, 1.0, PRE)?,
        }))
    }

    /// The geometry of parameters already checked, with the 1/(B − A) it keeps.
    fn checked(p: GeometryParameters) -> Self {
        Self {
            block_radius: p.block_radius,
            frame_radius: p.frame_radius,
            support_length: p.support_length,
            thickness: p.thickness,
            active_prestretch: p.active_prestretch,
            passive_prestretch: p.passive_prestretch,
            per_width: 1.0 / (p.frame_radius - p.block_radius),
        }
    }

    /// The paper's actuator: A = 15 mm, B = 35 mm (as its calculations use it), L0 = 28 mm,
    /// H0 = 0.224 mm, λa(p) = λp(p) = 1.5.
    #[must_use]
    pub fn paper() -> Self {
        Self::checked(GeometryParameters {
            block_radius: 0.015,
            frame_radius: 0.035,
            support_length: 0.028,
            thickness: 0.224e-3,
            active_prestretch: 1.5,
            passive_prestretch: 1.5,
        })
    }

    /// A, the block radius, in m.
    #[must_use]
    pub fn block_radius(&self) -> f64 {
        self.block_radius
    }
    /// B, the frame radius, in m.
    #[must_use]
    pub fn frame_radius(&self) -> f64 {
        self.frame_radius
    }
    /// L0, the support length, in m.
    #[must_use]
    pub fn support_length(&self) -> f64 {
        self.support_length
    }
    /// H0, the film thickness before pre-stretch, in m.
    #[must_use]
    pub fn thickness(&self) -> f64 {
        self.thickness
    }
    /// λa(p), the active film's pre-stretch.
    #[must_use]
    pub fn active_prestretch(&self) -> f64 {
        self.active_prestretch
    }
    /// λp(p), the passive film's pre-stretch.
    #[must_use]
    pub fn passive_prestretch(&self) -> f64 {
        self.passive_prestretch
    }
    /// w = B − A, the width of each film annulus, in m.
    #[must_use]
    pub fn film_width(&self) -> f64 {
        self.frame_radius - self.block_radius
    }

    /// The reference volume of a film pre-stretched by `prestretch`: the annulus of width w at
    /// radius A, brought back to its unstretched size, 2π A H0 w / λpre², in m³. The cone model
    /// treats each film as this annulus, which is what makes the force balance a gradient
    /// (see `dea-dynamics`).
    #[must_use]
    pub fn reference_volume(&self, prestretch: f64) -> f64 {
        2.0 * std::f64::consts::PI * self.block_radius * self.thickness * self.film_width()
            / (prestretch * prestretch)
    }

    fn check_position(&self, position: f64) -> Result<f64, GeometryError> {
        if position.is_finite() && (0.0..=self.support_length).contains(&position) {
            Ok(position)
        } else {
            Err(GeometryError::PositionOutOfRange {
                position,
                support_length: self.support_length,
            })
        }
    }

    /// The active film's cone when the block is at D (`position`, m, in [0, L0]).
    pub fn active_cone(&self, position: f64) -> Result<Cone, GeometryError> {
        let d = self.check_position(position)?;
        Ok(self.cone(self.active_prestretch, d, 1.0))
    }

    /// The passive film's cone, of height L0 − D, when the block is at D (`position`, m, in
    /// [0, L0]). Its derivatives are taken in D, so they carry the sign of d(L0 − D)/dD = −1.
    pub fn passive_cone(&self, position: f64) -> Result<Cone, GeometryError> {
        let d = self.check_position(position)?;
        Ok(self.cone(self.passive_prestretch, self.support_length - d, -1.0))
    }

    /// The cone of a film of pre-stretch `prestretch` at height `height` (m) over the annulus
    /// of width w = B − A; `sign` is d(height)/dD.
    fn cone(&self, prestretch: f64, height: f64, sign: f64) -> Cone {
        let w = self.film_width();
        // The generator's length √(s² + w²): the plain formula where its squares cannot
        // overflow or underflow (it is the hot path of every ODE step), hypot beyond.
        let length = if (1e-150..1e150).contains(&w) && height.abs() < 1e150 {
            (height * height + w * w).sqrt()
        } else {
            height.hypot(w)
        };
        // One division (1/w is kept) where the quotients as written took five in a chain.
        let (per_length, per_width) = (1.0 / length, self.per_width);
        let cos_theta = w * per_length;
        Cone {
            radial_stretch: prestretch * length * per_width,
            hoop_stretch: prestretch,
            sin_theta: height * per_length,
            d_radial_stretch: sign * prestretch * height * per_width * per_length,
            d_sin_theta: sign * cos_theta * cos_theta * per_length,
        }
    }

    /// The height D at which a film of pre-stretch `prestretch` reaches the radial stretch
    /// `radial_stretch`, the inverse of Eq. 5 (in m; `None` below the pre-stretch).
    #[must_use]
    pub fn height_at_radial_stretch(&self, prestretch: f64, radial_stretch: f64) -> Option<f64> {
        let r = radial_stretch / prestretch;
        (r >= 1.0).then(|| self.film_width() * ((r - 1.0) * (r + 1.0)).sqrt())
    }
}

/// The crate README's examples, compiled and run as doc tests so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct CrateReadme;
