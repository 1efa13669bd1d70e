//! The DOP853 tableau against every order condition of Butcher's theory, generated from the
//! rooted trees rather than listed by hand: a Runge–Kutta method (A, b, c) has order p when
//! Σᵢ bᵢ Φᵢ(t) = 1/γ(t) for every rooted tree t of at most p nodes, where Φ(t) is the tree's
//! elementary weight (a leaf gives 1 at every stage; a node gives the product over its
//! subtrees u of A Φ(u)) and γ(t) its density (the order times the densities of its
//! subtrees). There are 1, 1, 2, 4, 9, 20, 48 and 115 trees of orders 1 to 8, 200 in all.
//!
//! A continuous extension y(t + θh) = y + h Σ bⱼ(θ) kⱼ has order q when
//! Σ bⱼ(θ) Φⱼ(t) = θ^ρ(t)/γ(t) for every tree of at most q nodes and every θ in [0, 1].
//!
//! Round-off: each condition is a sum of products of coefficients of size up to some 10², so
//! it is met to a small multiple of ε times the sum of its terms' magnitudes, which is what
//! the tests allow (a transcription error of one digit in the 30-digit coefficients moves a
//! condition by far more).

#![allow(
    clippy::panic,
    clippy::expect_used,
    clippy::unwrap_used,
    reason = "tests"
)]
#![allow(
    clippy::float_cmp,
    reason = "densities are small integers, exact in f64"
)]

use dea_ode::rk8::tableau::{A, B, BHH, C, D, E5, STAGES, STEP_STAGES};

/// A rooted tree, as the indices (into the list of all trees) of its subtrees, sorted.
#[derive(Debug, Clone)]
struct Tree {
    children: Vec<usize>,
    order: usize,
    density: f64,
}

/// Every rooted tree of at most `max` nodes, each once, ordered by order: a tree of order n is
/// a multiset of trees whose orders sum to n − 1, enumerated as non-decreasing index lists.
fn trees(max: usize) -> Vec<Tree> {
    let mut all = vec![Tree {
        children: Vec::new(),
        order: 1,
        density: 1.0,
    }];
    for n in 2..=max {
        let known = all.len();
        let mut found = Vec::new();
        let mut stack = Vec::new();
        multisets(&all[..known], n - 1, 0, &mut stack, &mut found);
        for children in found {
            #[allow(clippy::cast_precision_loss)]
            let density = n as f64 * children.iter().map(|&c| all[c].density).product::<f64>();
            all.push(Tree {
                children,
                order: n,
                density,
            });
        }
    }
    all
}

/// The multisets of trees (indices ≥ `from`, non-decreasing) whose orders sum to `left`.
fn multisets(
    known: &[Tree],
    left: usize,
    from: usize,
    stack: &mut Vec<usize>,
    found: &mut Vec<Vec<usize>>,
) {
    if left == 0 {
        found.push(stack.clone());
        return;
    }
    for i in from..known.len() {
        if known[i].order <= left {
            stack.push(i);
            multisets(known, left - known[i].order, i, stack, found);
            stack.pop();
        }
    }
}

/// The elementary weights Φᵢ(t) of every tree at every stage of the matrix `a`, with the sum
/// of magnitudes of the terms behind each (for the round-off bound).
fn weights(all: &[Tree], a: &[[f64; STAGES]; STAGES]) -> Vec<([f64; STAGES], [f64; STAGES])> {
    let mut out: Vec<([f64; STAGES], [f64; STAGES])> = Vec::with_capacity(all.len());
    for t in all {
        let mut phi = [1.0; STAGES];
        let mut mag = [1.0; STAGES];
        for &u in &t.children {
            let (pu, mu) = out[u];
            for i in 0..STAGES {
                let (s, m) = (0..STAGES).fold((0.0, 0.0), |(s, m), j| {
                    (s + a[i][j] * pu[j], m + (a[i][j] * mu[j]).abs())
                });
                phi[i] *= s;
                mag[i] *= m;
            }
        }
        out.push((phi, mag));
    }
    out
}

/// The coupling matrix with stage 13 (index 12) as the step's end, y + h Σ bⱼ kⱼ: the row
/// the tableau leaves empty because that stage's argument is the new point itself.
fn coupling() -> [[f64; STAGES]; STAGES] {
    let mut a = A;
    a[STEP_STAGES][..STEP_STAGES].copy_from_slice(&B);
    a
}

/// The largest residual of Σ wᵢ Φᵢ(t) = scale/γ(t) over `trees`, each in units of the
/// round-off bound 64 ε Σ |wᵢ| |Φᵢ|, with the tree's index.
fn worst(
    all: &[Tree],
    phi: &[([f64; STAGES], [f64; STAGES])],
    w: &[f64; STAGES],
    scale: impl Fn(&Tree) -> f64,
    orders: std::ops::RangeInclusive<usize>,
) -> (f64, usize) {
    let mut worst = (0.0, 0);
    for (k, t) in all.iter().enumerate() {
        if !orders.contains(&t.order) {
            continue;
        }
        let (p, m) = &phi[k];
        let sum: f64 = (0..STAGES).map(|i| w[i] * p[i]).sum();
        let bound: f64 = (0..STAGES).map(|i| (w[i] * m[i]).abs()).sum::<f64>() + 1.0;
        let r = (sum - scale(t) / t.density).abs() / (64.0 * f64::EPSILON * bound);
        if r > worst.0 {
            worst = (r, k);
        }
    }
    worst
}

fn padded(w: &[f64]) -> [f64; STAGES] {
    let mut out = [0.0; STAGES];
    out[..w.len()].copy_from_slice(w);
    out
}

#[test]
fn the_trees_are_counted_as_butcher_counts_them() {
    let all = trees(9);
    let counts: Vec<usize> = (1..=9)
        .map(|n| all.iter().filter(|t| t.order == n).count())
        .collect();
    // OEIS A000081.
    assert_eq!(counts, [1, 1, 2, 4, 9, 20, 48, 115, 286]);
    // The bushy tree of order n has density n, the tall one n!.
    let tall = all.iter().filter(|t| t.order == 5).map(|t| t.density);
    assert_eq!(tall.clone().fold(f64::INFINITY, f64::min), 5.0);
    assert_eq!(tall.fold(0.0, f64::max), 120.0);
}

#[test]
fn the_nodes_are_the_row_sums() {
    let a = coupling();
    for i in 0..STAGES {
        let s: f64 = a[i].iter().sum();
        assert!(
            (s - C[i]).abs() < 1e-14,
            "stage {i}: {s} against c = {}",
            C[i]
        );
    }
}

#[test]
fn the_solution_meets_all_200_conditions_of_order_8_and_not_all_of_order_9() {
    let all = trees(9);
    let phi = weights(&all, &coupling());
    let b = padded(&B);
    let (r, k) = worst(&all, &phi, &b, |_| 1.0, 1..=8);
    assert!(r <= 1.0, "tree {k} {:?}: {r} round-off bounds", all[k]);
    // The method is of order 8 exactly: some condition of order 9 fails by far more.
    let (r9, _) = worst(&all, &phi, &b, |_| 1.0, 9..=9);
    assert!(r9 > 1e6, "order 9 met to {r9} round-off bounds");
}

#[test]
fn the_embedded_solutions_are_of_orders_5_and_3() {
    let all = trees(6);
    let phi = weights(&all, &coupling());
    // The fifth-order solution is the eighth-order one less the estimate Σ Eⱼ kⱼ.
    let b5: [f64; STAGES] = std::array::from_fn(|i| padded(&B)[i] - padded(&E5)[i]);
    let (r, k) = worst(&all, &phi, &b5, |_| 1.0, 1..=5);
    assert!(r <= 1.0, "order 5, tree {k}: {r}");
    assert!(worst(&all, &phi, &b5, |_| 1.0, 6..=6).0 > 1e6);
    // The third-order one lives on stages 1, 9 and 12.
    let mut b3 = [0.0; STAGES];
    (b3[0], b3[8], b3[11]) = (BHH[0], BHH[1], BHH[2]);
    let (r, k) = worst(&all, &phi, &b3, |_| 1.0, 1..=3);
    assert!(r <= 1.0, "order 3, tree {k}: {r}");
    assert!(worst(&all, &phi, &b3, |_| 1.0, 4..=4).0 > 1e6);
}

/// The dense output's weights bⱼ(θ), read off the interpolant that `rk8` evaluates:
/// y + θ(c₁ + (1−θ)(c₂ + θ(c₃ + (1−θ)(c₄ + θ(c₅ + (1−θ)(c₆ + θ c₇)))))) with c₁ = h Σ bⱼ kⱼ,
/// c₂ = h k₁ − c₁, c₃ = c₁ − h k₁₃ − c₂ and c₄₊ᵣ = h Σ D_rⱼ kⱼ.
fn dense_weights(theta: f64) -> [f64; STAGES] {
    let s1 = 1.0 - theta;
    let b = padded(&B);
    std::array::from_fn(|j| {
        let unit = |i: usize| f64::from(u8::from(i == j));
        let c1 = b[j];
        let c2 = unit(0) - c1;
        let c3 = c1 - unit(STEP_STAGES) - c2;
        let par = D[0][j] + theta * (D[1][j] + s1 * (D[2][j] + theta * D[3][j]));
        theta * (c1 + s1 * (c2 + theta * (c3 + s1 * par)))
    })
}

#[test]
fn the_dense_output_is_of_order_7_at_every_theta() {
    let all = trees(8);
    let phi = weights(&all, &coupling());
    // The weights are polynomials of degree 8 in θ: eleven points settle them.
    for k in 0..=10 {
        let theta = f64::from(k) / 10.0;
        let w = dense_weights(theta);
        let (r, t) = worst(&all, &phi, &w, |t| theta.powi(t.order as i32), 1..=7);
        assert!(r <= 1.0, "θ = {theta}, tree {t} {:?}: {r}", all[t]);
    }
    // And not of order 8 inside the step.
    let w = dense_weights(0.5);
    assert!(worst(&all, &phi, &w, |t| 0.5f64.powi(t.order as i32), 8..=8).0 > 1e6);
}
