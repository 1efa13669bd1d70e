//! When Newton's method on a period map has converged: the one rule of elastic and viscous
//! shooting.
//!
//! A round stops at an iterate whose scaled residual |P(x) − x| is at most the requested
//! tolerance. It also stops, converged, where the residual has fallen as far as the flow map
//! can resolve: at or below the map's own accuracy (rtol |x| + atol a state, in the residual's
//! scales), on an iteration that did not halve it. There the residual is the integration's
//! error, not the distance to the orbit, and more iterations only wander in it: an adaptive
//! integrator changes its steps when the start moves by a round-off, and the map moves with
//! them by up to its tolerance.
//!
//! Measured (docs/performance.md, "One BDF"): on the paper's design with one 300 kPa branch
//! of τ = 1e-5 s, at the scene's default rtol 1e-8, both BDFs' maps wander by 1e-10 to 5e-10
//! of L0 from one start to the next, against a shooting tolerance of 1e-11. Newton's method
//! reaches that band in three iterations and, by the tolerance alone, then stays in it for
//! the other twenty-seven. A round that still converges quadratically halves its residual on
//! every iteration, so it meets the tolerance as before.

/// The stopping rule of one round of Newton's method on a period map.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Stopping {
    tolerance: f64,
    rtol: f64,
    atol: f64,
    previous: f64,
}

impl Stopping {
    /// The rule for a residual `tolerance`, with the flow map integrated to `rtol` and `atol`.
    pub(crate) fn new(tolerance: f64, rtol: f64, atol: f64) -> Self {
        Self {
            tolerance,
            rtol,
            atol,
            previous: f64::INFINITY,
        }
    }

    /// Whether the iterate whose start is `start`, its image `image` and the residual's
    /// scale of each state `scales` (the residual is max |image − start| / scale) has
    /// converged; `residual` is that maximum.
    pub(crate) fn converged(
        &mut self,
        residual: f64,
        start: &[f64],
        image: &[f64],
        scales: impl Fn(usize) -> f64,
    ) -> bool {
        let floor = start
            .iter()
            .zip(image)
            .enumerate()
            .map(|(i, (a, b))| (self.rtol * a.abs().max(b.abs()) + self.atol) / scales(i))
            .fold(0.0, f64::max);
        let stalled = residual > 0.5 * self.previous;
        self.previous = residual;
        residual <= self.tolerance || (stalled && residual <= floor)
    }
}

#[cfg(test)]
mod tests {
    use super::Stopping;

    /// A residual at the map's accuracy stops the round only once it stops falling; one
    /// above it never does; the tolerance always does.
    #[test]
    fn the_round_stops_at_the_tolerance_or_where_the_residual_stalls_within_the_maps_accuracy() {
        // rtol 1e-8 on a state of 0.5 in unit scale: the map resolves 5e-9 (+ atol 1e-12).
        let start = [0.5];
        let run = |residuals: &[f64]| {
            let mut s = Stopping::new(1e-11, 1e-8, 1e-12);
            residuals
                .iter()
                .position(|&r| s.converged(r, &start, &[0.5 + r], |_| 1.0))
        };
        // Quadratic convergence: stops at the tolerance, not on the way.
        assert_eq!(run(&[1e-3, 1e-6, 1e-9, 1e-13]), Some(3));
        // Wandering in the band of the map's error: stops on the first that did not halve.
        assert_eq!(run(&[1e-3, 6e-6, 4.7e-11, 4.8e-11, 1e-11]), Some(3));
        assert_eq!(run(&[1e-3, 6e-6, 1.2e-10, 3e-10]), Some(3));
        // Stalled above the map's accuracy: not an orbit.
        assert_eq!(run(&[1e-3, 1e-6, 9e-7, 9e-7, 9e-7]), None);
        // The first iterate never counts as stalled.
        assert_eq!(run(&[1e-9]), None);
    }

    /// The floor is the largest of the states' accuracies in their scales.
    #[test]
    fn the_floor_is_the_least_resolved_state_in_its_scale() {
        // State 0 resolves 1e-8·2/4 = 5e-9 in scale 4, state 1 1e-8·1/1 + 1e-12: the floor is
        // 1.0001e-8, so 8e-9 stalled is within it and 2e-8 is not.
        let scales = |i: usize| if i == 0 { 4.0 } else { 1.0 };
        let mut s = Stopping::new(1e-14, 1e-8, 1e-12);
        assert!(!s.converged(1e-8, &[2.0, 1.0], &[2.0, 1.0], scales));
        assert!(s.converged(8e-9, &[2.0, 1.0], &[2.0, 1.0], scales));
        let mut s = Stopping::new(1e-14, 1e-8, 1e-12);
        assert!(!s.converged(2e-8, &[2.0, 1.0], &[2.0, 1.0], scales));
        assert!(!s.converged(2e-8, &[2.0, 1.0], &[2.0, 1.0], scales));
    }
}
