//! The meridian of an equilibrium sampled: its profile, its local margins to failure and its
//! capacitance.

use super::meridian::{STATES, nominal};
use super::{
    LocalMargins, MembraneEquilibrium, MembraneError, MembraneFilm, MeridianPoint, Place, Slack,
};

impl MembraneFilm {
    /// The meridian of `equilibrium` at `points` (at least 2) reference radii evenly spaced
    /// from the block's rim to the frame.
    ///
    /// # Errors
    /// As [`MembraneFilm::solve`]'s integration.
    pub fn profile(
        &self,
        equilibrium: &MembraneEquilibrium,
        points: usize,
        tolerance: f64,
    ) -> Result<Vec<MeridianPoint>, MembraneError> {
        let n = points.max(2);
        let a = self.rho_inner();
        #[allow(clippy::cast_precision_loss)]
        let rhos: Vec<f64> = (0..n)
            .map(|k| a + (1.0 - a) * k as f64 / (n - 1) as f64)
            .collect();
        let (d, v) = (equilibrium.deflection, equilibrium.voltage);
        let rb = self.reference_outer();
        let maxwell = self.maxwell(v);
        let mut out = Vec::with_capacity(n);
        let mut push = |rho: f64, y: [f64; STATES]| {
            let [l1, l2, ..] = y;
            out.push(
                nominal(&self.elastic, maxwell, l1, l2).map(|w| MeridianPoint {
                    reference_radius: rho * rb,
                    radius: rho * rb * l2,
                    height: d - rb * y[3],
                    stretch_1: l1,
                    stretch_2: l2,
                    stress_1: l1 * w.s1,
                    stress_2: l2 * w.s2,
                    field: v * l1 * l2 / self.thickness,
                }),
            );
        };
        push(a, self.initial(equilibrium.start));
        self.integrate(d, v, equilibrium.start, tolerance, &rhos[1..], &mut push)?;
        out.into_iter()
            .collect::<Result<_, _>>()
            .map_err(|e| MembraneError::NoTautMembrane {
                deflection: d,
                voltage: v,
                reason: Slack::Material(e),
            })
    }

    /// The film's capacitance at `equilibrium`, in F: ∫ ε (λ1 λ2 / H0)² dV over the film,
    /// (2π ε / H0) ∫ (λ1 λ2)² R dR over its reference radii, whose ½ C Φ² is the Maxwell
    /// energy of its free energy. Simpson's rule on the meridian at 257 reference radii, each
    /// from the shot integrated to `tolerance` (the rule's error about 1e-10 relative on the
    /// paper's film, against 1025 radii).
    ///
    /// # Errors
    /// As [`MembraneFilm::profile`].
    pub fn capacitance(
        &self,
        equilibrium: &MembraneEquilibrium,
        tolerance: f64,
    ) -> Result<f64, MembraneError> {
        self.capacitance_with(equilibrium, tolerance, 257)
    }

    /// [`MembraneFilm::capacitance`] by Simpson's rule on `points` radii (made odd, at least
    /// 3).
    ///
    /// # Errors
    /// As [`MembraneFilm::profile`].
    pub fn capacitance_with(
        &self,
        equilibrium: &MembraneEquilibrium,
        tolerance: f64,
        points: usize,
    ) -> Result<f64, MembraneError> {
        let n = (points.max(3) / 2) * 2 + 1;
        let p = self.profile(equilibrium, n, tolerance)?;
        #[allow(clippy::cast_precision_loss)]
        let h = (p[n - 1].reference_radius - p[0].reference_radius) / (n - 1) as f64;
        let sum: f64 = p
            .iter()
            .enumerate()
            .map(|(k, q)| {
                let w = if k == 0 || k == n - 1 {
                    1.0
                } else if k % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                let s = q.stretch_1 * q.stretch_2;
                w * s * s * q.reference_radius
            })
            .sum();
        Ok(std::f64::consts::TAU * self.permittivity / self.thickness * sum * h / 3.0)
    }

    /// The least stress and the largest breakdown ratio along the meridian of `equilibrium`:
    /// a scan of `points` (at least 3) evenly spaced reference radii, each interior extremum
    /// refined by the parabola through its neighbours.
    ///
    /// # Errors
    /// As [`MembraneFilm::profile`].
    pub fn local_margins(
        &self,
        equilibrium: &MembraneEquilibrium,
        points: usize,
        tolerance: f64,
    ) -> Result<LocalMargins, MembraneError> {
        let p = self.profile(equilibrium, points.max(3), tolerance)?;
        let stress = |q: &MeridianPoint| q.stress_1.min(q.stress_2);
        // H0/(λ1 λ2): a point's voltage over its field.
        let gap = |q: &MeridianPoint| self.thickness / (q.stretch_1 * q.stretch_2);
        let eps = self.permittivity;
        let critical_fields: Vec<f64> = p
            .iter()
            .map(|q| {
                self.breakdown
                    .critical_field(q.stretch_1, q.stretch_2)
                    .map_err(|e| MembraneError::NoTautMembrane {
                        deflection: equilibrium.deflection,
                        voltage: equilibrium.voltage,
                        reason: Slack::Material(e),
                    })
            })
            .collect::<Result<_, _>>()?;
        let stresses: Vec<f64> = p.iter().map(stress).collect();
        let ratios: Vec<f64> = p
            .iter()
            .zip(&critical_fields)
            .map(|(q, e)| q.field.abs() / e)
            .collect();
        let slack_voltages: Vec<f64> = p
            .iter()
            .map(|q| gap(q) * ((stress(q) + eps * q.field * q.field).max(0.0) / eps).sqrt())
            .collect();
        let breakdown_voltages: Vec<f64> = p
            .iter()
            .zip(&critical_fields)
            .map(|(q, e)| e * gap(q))
            .collect();
        let (least_stress, least_stress_at) = extremum(&p, &stresses, |a, b| a < b);
        let (breakdown_ratio, breakdown_at) = extremum(&p, &ratios, |a, b| a > b);
        let (loss_of_tension_voltage, loss_of_tension_voltage_at) =
            extremum(&p, &slack_voltages, |a, b| a < b);
        let (breakdown_voltage, breakdown_voltage_at) =
            extremum(&p, &breakdown_voltages, |a, b| a < b);
        Ok(LocalMargins {
            least_stress,
            least_stress_at,
            breakdown_ratio,
            breakdown_at,
            loss_of_tension_voltage,
            loss_of_tension_voltage_at,
            breakdown_voltage,
            breakdown_voltage_at,
        })
    }
}

/// The extremum of `values` over the sampled meridian `p` (`better(a, b)`: a is more
/// extreme), refined by the parabola through the neighbours of an interior sample.
fn extremum(
    p: &[MeridianPoint],
    values: &[f64],
    better: impl Fn(f64, f64) -> bool,
) -> (f64, Place) {
    let mut k = 0;
    for (i, &v) in values.iter().enumerate() {
        if better(v, values[k]) {
            k = i;
        }
    }
    let at = |i: usize| Place {
        reference_radius: p[i].reference_radius,
        radius: p[i].radius,
    };
    if k == 0 || k + 1 == values.len() {
        return (values[k], at(k));
    }
    // Evenly spaced samples: the vertex of the parabola through (−1, y0), (0, y1), (1, y2).
    let (y0, y1, y2) = (values[k - 1], values[k], values[k + 1]);
    let curvature = y0 - 2.0 * y1 + y2;
    if curvature == 0.0 {
        return (y1, at(k));
    }
    let t = (0.5 * (y0 - y2) / curvature).clamp(-1.0, 1.0);
    let value = y1 - 0.25 * (y0 - y2) * t;
    let (here, towards) = (at(k), if t < 0.0 { at(k - 1) } else { at(k + 1) });
    let f = t.abs();
    (
        value,
        Place {
            reference_radius: here.reference_radius
                + (towards.reference_radius - here.reference_radius) * f,
            radius: here.radius + (towards.radius - here.radius) * f,
        },
    )
}
