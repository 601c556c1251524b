//! Load-independent cost of one Newton iteration of the endo solver vs the number of intervals
//! M, for `valgrind --tool=callgrind` instruction counts (`docs/benchmarks.md`, "Endo").
//!
//! ```text
//! endo_iteration_cost M K
//! ```
//! Builds the converged X-33 §6.2 (i = 51.6°) solution on M intervals (cold at M = 30, then a
//! warm fixed-t_f solve on M), then runs K Newton iterations at it: residual E, forward-AD block
//! Jacobian, banded solve. The setup is identical for every K, so
//! (I(K = 10) − I(K = 0)) / 10 is the instruction count of one iteration.

use ascent_endo::FinalTimeOptions;
use ascent_endo::example::{ConvergedMesh, X33Mission, x33_cold_solution, x33_problem};
use ascent_endo::linear::{BandedSolver, BlockSolver};
use ascent_endo::transcription::JacobianMethod;
use std::hint::black_box;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let m: usize = args.first().ok_or("usage: endo_iteration_cost M K")?.parse()?;
    let k: usize = args.get(1).ok_or("usage: endo_iteration_cost M K")?.parse()?;
    let (model, tc, init) = x33_problem(X33Mission::I51_6)?;
    let base = x33_cold_solution(&model, &init, tc.as_ref(), &FinalTimeOptions::auto(30))?;
    let converged = ConvergedMesh::new(&model, &init, tc.as_ref(), &base, m)?;
    let sys = converged.system(&model, tc.as_ref());
    let y = &converged.y;
    let mut e = vec![0.0; y.len()];
    let mut solver = BandedSolver::new();
    for _ in 0..k {
        sys.residual(black_box(y), &mut e);
        let jac = sys.jacobian(y, JacobianMethod::ForwardAd);
        let mut d: Vec<f64> = e.iter().map(|v| -v).collect();
        solver.solve(&jac, &mut d)?;
        black_box(&d);
    }
    Ok(())
}
