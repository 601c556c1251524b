//! Dog-leg tests on standard problems (Moré, Garbow, Hillstrom 1981, "Testing unconstrained
//! optimization software", ACM TOMS 7(1), problems 1, 13) and degenerate cases.

use super::*;

struct Fns<F, J>(usize, F, J);
impl<F: Fn(&DVector<f64>) -> DVector<f64>, J: Fn(&DVector<f64>) -> DMatrix<f64>> NonlinearSystem
    for Fns<F, J>
{
    fn dim(&self) -> usize {
        self.0
    }
    fn residual(&self, z: &DVector<f64>) -> Option<DVector<f64>> {
        Some((self.1)(z))
    }
    fn jacobian(&self, z: &DVector<f64>) -> Option<DMatrix<f64>> {
        Some((self.2)(z))
    }
}

#[test]
fn rosenbrock_as_equations_from_the_standard_start() {
    // MGH problem 1: s = (10(x₂ − x₁²), 1 − x₁), start (−1.2, 1), root (1, 1).
    let sys = Fns(
        2,
        |x: &DVector<f64>| DVector::from_vec(vec![10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]]),
        |x: &DVector<f64>| DMatrix::from_row_slice(2, 2, &[-20.0 * x[0], 10.0, -1.0, 0.0]),
    );
    let r = solve(&sys, &DVector::from_vec(vec![-1.2, 1.0]), &DoglegOptions::standard()).unwrap();
    println!(
        "Rosenbrock: {:?} in {} iterations, {} f, {} J",
        r.termination, r.n_iterations, r.n_residual_evals, r.n_jacobian_evals
    );
    assert_eq!(r.termination, Termination::Converged);
    assert!((r.z[0] - 1.0).abs() < 1e-10 && (r.z[1] - 1.0).abs() < 1e-10);
    // regress: deterministic counts of this implementation (a change in the radius logic shows here).
    assert_eq!((r.n_iterations, r.n_residual_evals, r.n_jacobian_evals), (12, 13, 7));
}

#[test]
fn powell_singular_function_converges_despite_singular_jacobian_at_root() {
    // MGH problem 13: root 0 where the Jacobian has rank 2; start (3, −1, 0, 1).
    let s5 = 5f64.sqrt();
    let s10 = 10f64.sqrt();
    let sys = Fns(
        4,
        move |x: &DVector<f64>| {
            DVector::from_vec(vec![
                x[0] + 10.0 * x[1],
                s5 * (x[2] - x[3]),
                (x[1] - 2.0 * x[2]).powi(2),
                s10 * (x[0] - x[3]).powi(2),
            ])
        },
        move |x: &DVector<f64>| {
            let a = 2.0 * (x[1] - 2.0 * x[2]);
            let b = 2.0 * s10 * (x[0] - x[3]);
            DMatrix::from_row_slice(
                4,
                4,
                &[1.0, 10.0, 0.0, 0.0, 0.0, 0.0, s5, -s5, 0.0, a, -2.0 * a, 0.0, b, 0.0, 0.0, -b],
            )
        },
    );
    let mut opt = DoglegOptions::standard();
    opt.residual_tol = 1e-12;
    let r = solve(&sys, &DVector::from_vec(vec![3.0, -1.0, 0.0, 1.0]), &opt).unwrap();
    println!(
        "Powell singular: {:?} in {} iterations, |s| = {:e}",
        r.termination, r.n_iterations, r.residual_norm
    );
    assert_eq!(r.termination, Termination::Converged);
    assert!(r.z.amax() < 1e-4);
}

#[test]
fn rank_deficient_everywhere_still_finds_a_root() {
    // Two copies of the same equation x² + y² = 1: the Jacobian has rank 1 everywhere.
    let sys = Fns(
        2,
        |x: &DVector<f64>| {
            let c = x[0] * x[0] + x[1] * x[1] - 1.0;
            DVector::from_vec(vec![c, 2.0 * c])
        },
        |x: &DVector<f64>| {
            DMatrix::from_row_slice(2, 2, &[2.0 * x[0], 2.0 * x[1], 4.0 * x[0], 4.0 * x[1]])
        },
    );
    let r = solve(&sys, &DVector::from_vec(vec![2.0, 0.5]), &DoglegOptions::standard()).unwrap();
    assert_eq!(r.termination, Termination::Converged);
    assert!((r.z.norm() - 1.0).abs() < 1e-10);
}

#[test]
fn no_root_is_reported_not_converged() {
    // s = x² + 1 has no real root; the minimum of s² is at x = 0.
    let sys = Fns(
        1,
        |x: &DVector<f64>| DVector::from_vec(vec![x[0] * x[0] + 1.0]),
        |x: &DVector<f64>| DMatrix::from_row_slice(1, 1, &[2.0 * x[0]]),
    );
    let r = solve(&sys, &DVector::from_vec(vec![1.5]), &DoglegOptions::standard()).unwrap();
    assert_ne!(r.termination, Termination::Converged);
    assert!(r.z[0].abs() < 1e-3, "{:?}", r);
}

#[test]
fn invalid_options_and_sizes_are_errors() {
    let sys = Fns(1, |x: &DVector<f64>| x.clone(), |_: &DVector<f64>| DMatrix::identity(1, 1));
    let mut opt = DoglegOptions::standard();
    opt.residual_tol = -1.0;
    assert!(solve(&sys, &DVector::from_vec(vec![1.0]), &opt).is_err());
    assert!(solve(&sys, &DVector::from_vec(vec![1.0, 2.0]), &DoglegOptions::standard()).is_err());
}

#[test]
fn all_finite_flags_nan_and_infinities() {
    assert!(super::all_finite(&[0.0, -1e308, 1e308, f64::MIN_POSITIVE]));
    assert!(super::all_finite(&[]));
    assert!(!super::all_finite(&[1.0, f64::NAN]));
    assert!(!super::all_finite(&[f64::INFINITY, 1.0]));
    assert!(!super::all_finite(&[1.0, f64::NEG_INFINITY]));
}
