//! The §10 fixed-point iteration on the state at the junction τ₁ (eqs. 1–3), in the report's
//! step numbering:
//!
//! ```text
//! 1. k = 0, x⁽⁰⁾(τ₁) from the start (LinkStart)
//! 2. exo:  from x⁽ᵏ⁾(τ₁) and m(τ₁) to the target orbit             → p̂⁽ᵏ⁾ = p(τ₁)
//! 3. endo: from the state at t₀, fixed final time τ₁, p(τ₁) = p̂⁽ᵏ⁾ → x̃⁽ᵏ⁺¹⁾(τ₁)
//! 4. stop if ‖x̃⁽ᵏ⁺¹⁾ − x⁽ᵏ⁾‖ ≤ δ, else x⁽ᵏ⁺¹⁾ = ε x̃⁽ᵏ⁺¹⁾ + (1 − ε) x⁽ᵏ⁾   (eq. 1)
//!    (optionally Anderson-accelerated, [`Anderson`]); k = k + 1, back to 2
//! ```
//!
//! At the fixed point state and costate are continuous at τ₁ and the two solutions form one
//! extremal from t₀ to orbit. The exo costate is defined up to a positive factor (its §8
//! normalisation); the endo problem is homogeneous in p, so imposing p̂ as it comes fixes the
//! endo costate's scale without changing its trajectory. The first endo solve starts from the
//! start trajectory sampled on the [t₀, τ₁] mesh with its costate scaled to |p̂_V|, or — from
//! a junction-state guess alone — by density continuation; later ones warm from the previous
//! endo solution with its LU factors (chord steps), the exo solves warm from the previous exo
//! solution. The warm endo solves leave out their node table
//! ([`ascent_endo::solve_warm_without_nodes`]): x̃(τ₁) comes from the unknowns, and only the
//! returned solution's table is filled (the same solution bit for bit, M + 1 optimal-control
//! evaluations fewer in each iteration but the last).
//!
//! Assumptions (stated, not checked): after τ₁ the vehicle flies in vacuum (the exo model: no
//! drag, vacuum thrust, linear gravity per burn, §7.3), so τ₁ should lie where the atmosphere
//! no longer matters (the report: about 90 km); the mass at τ₁ is the endo model's prescribed
//! schedule m(τ₁); the exo arcs are those still to fly after τ₁, in the same inertial frame and
//! nd units (§4.4) as the endo model and the terminal conditions.

use crate::error::LinkError;
use crate::junction::JunctionCostate;
use ascent_endo::{
    ContinuationOptions, EndoError, EndoModel, InitialState, Mesh, NewtonOptions, NewtonState,
    Solution, SolutionWithoutNodes, VacuumGuess, linear_guess, solve_warm_without_nodes,
    solve_with_continuation,
};
use ascent_exo::{ArcSpec, ExoProblem, ExoSolution, SolverOptions};
use ascent_modes::TerminalConditions;
use nalgebra::{DMatrix, DVector, SVector, Vector3};

/// Options of [`link`].
#[derive(Debug, Clone)]
pub struct LinkOptions {
    /// Junction time τ₁ (mission time), s.
    pub junction_time_s: f64,
    /// ε of eq. (1), in (0, 1].
    pub relaxation: f64,
    /// δ of step 4 for the position, m.
    pub position_tolerance_m: f64,
    /// δ of step 4 for the velocity, m/s.
    pub velocity_tolerance_m_s: f64,
    /// Largest number of fixed-point iterations.
    pub max_iterations: usize,
    /// Intervals of the endo mesh on [t₀, τ₁].
    pub endo_intervals: usize,
    /// Depth m of the Anderson acceleration of eq. (1) (0: the report's plain relaxation; see
    /// [`Anderson`]).
    pub anderson_depth: usize,
    /// Newton options of the endo solves.
    pub endo_newton: NewtonOptions,
    /// Options of the exo solves.
    pub exo: SolverOptions,
}

impl LinkOptions {
    /// ε = 0.4, Anderson depth 4, δ = 1 mm and 1 mm/s, 30 iterations, 60 endo intervals, the
    /// solvers' defaults (why these: crate tests and [`Anderson`]).
    pub fn auto(junction_time_s: f64) -> Self {
        Self {
            junction_time_s,
            relaxation: 0.4,
            anderson_depth: 4,
            position_tolerance_m: 1e-3,
            velocity_tolerance_m_s: 1e-3,
            max_iterations: 30,
            endo_intervals: 60,
            endo_newton: NewtonOptions::auto(),
            exo: SolverOptions::standard(),
        }
    }
}

/// How the iteration ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinkTermination {
    /// ‖x̃ − x‖ ≤ δ (both parts).
    Converged,
    /// [`LinkOptions::max_iterations`] reached; the last pair is returned.
    MaxIterations,
}

/// One fixed-point iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkIterate {
    /// k.
    pub iteration: usize,
    /// |r̃⁽ᵏ⁺¹⁾(τ₁) − r⁽ᵏ⁾(τ₁)|, m.
    pub position_change_m: f64,
    /// |Ṽ⁽ᵏ⁺¹⁾(τ₁) − V⁽ᵏ⁾(τ₁)|, m/s.
    pub velocity_change_m_s: f64,
    /// Dog-leg iterations of the exo solve.
    pub exo_iterations: usize,
    /// Newton iterations of the endo solve.
    pub endo_iterations: usize,
    /// Mission time of insertion of this iteration's exo solution, s.
    pub final_time_s: f64,
    /// Final mass of this iteration's exo solution, kg.
    pub final_mass_kg: f64,
}

/// The linked extremal: the endo solution on [t₀, τ₁] and the exo solution from τ₁.
#[derive(Debug, Clone)]
pub struct LinkedSolution {
    /// Endo part, ending at τ₁ with p(τ₁) = the exo part's initial costate.
    pub endo: Solution,
    /// Exo part, starting at τ₁ (its times are relative to τ₁).
    pub exo: ExoSolution,
    /// τ₁, s.
    pub junction_time_s: f64,
    /// Every iteration.
    pub history: Vec<LinkIterate>,
    /// Why the iteration stopped.
    pub termination: LinkTermination,
}

impl LinkedSolution {
    /// Insertion time (mission time), s.
    pub fn final_time_s(&self) -> f64 {
        self.junction_time_s + self.exo.final_time_s()
    }

    /// Mass at insertion, kg.
    pub fn final_mass_kg(&self) -> f64 {
        self.exo.final_mass_kg()
    }
}

/// Where the iteration starts.
#[derive(Debug, Clone, Copy)]
pub enum LinkStart<'a> {
    /// A trajectory from the same initial state that reaches past τ₁, or ends at most
    /// [`GUESS_EXTENSION_S`] before it (an endo-only solve to orbit, or the previous guidance
    /// cycle's linked endo part): x⁽⁰⁾(τ₁) and the first endo solve's warm start are sampled
    /// from it (extended linearly past its end), its costate scaled to |p̂_V|.
    Trajectory(&'a Solution),
    /// Only a guess of the junction state ("a starting estimate of the state at τ₁", §10): the
    /// first endo solve is a cold start by density continuation (§5.4 eq. 19, ε = 0 → 1) from
    /// the linear guess ending on (x⁽⁰⁾(τ₁), p̂⁽⁰⁾) ([`ascent_endo::linear_guess`]); no endo
    /// solution is needed beforehand.
    JunctionState {
        /// Position at τ₁ (the solvers' inertial frame, from the Earth's centre), m.
        position_m: Vector3<f64>,
        /// Inertial velocity at τ₁, m/s.
        velocity_m_s: Vector3<f64>,
    },
    /// The previous guidance cycle's linked solution (the same τ₁ and arcs, or a τ₁ moved by
    /// the junction's own prediction, e.g. an altitude junction): as `Trajectory` with
    /// its endo part, and the first exo solve warm-started from its exo part.
    Previous(&'a LinkedSolution),
}

/// How far τ₁ may lie past the end of the start's endo trajectory, s: the guess is extended
/// linearly over its last interval. A junction predicted from the trajectory (an altitude
/// junction) moves by a fraction of a second from one cycle to the next.
pub const GUESS_EXTENSION_S: f64 = 2.0;

/// Runs the §10 iteration from `start`, with `exo_arcs` the arcs after τ₁ (e.g.
/// [`crate::exo_arcs_after`]) and `terminal` the insertion conditions of the exo part (module
/// doc).
///
/// # Errors
/// [`LinkError`]: invalid options, τ₁ outside the guess trajectory, or a failed sub-solve (with
/// the iteration at which it failed).
pub fn link(
    model: &EndoModel,
    initial: &InitialState,
    start: LinkStart<'_>,
    exo_arcs: &[ArcSpec],
    terminal: &dyn TerminalConditions,
    opts: &LinkOptions,
) -> Result<LinkedSolution, LinkError> {
    check_options(opts)?;
    let tau1 = opts.junction_time_s;
    let t0 = initial.time_s;
    let t_end = match start {
        LinkStart::Trajectory(guess) | LinkStart::Previous(LinkedSolution { endo: guess, .. })
            if guess.nodes.len() < 2 =>
        {
            return Err(LinkError::ShortGuess { nodes: guess.nodes.len() });
        }
        LinkStart::Trajectory(guess) | LinkStart::Previous(LinkedSolution { endo: guess, .. }) => {
            guess.final_time_s()
        }
        LinkStart::JunctionState { .. } => f64::INFINITY,
    };
    if !(tau1 > t0 && tau1 <= t_end + GUESS_EXTENSION_S) {
        return Err(LinkError::JunctionOutside {
            junction_time_s: tau1,
            start_s: t0,
            end_s: t_end + GUESS_EXTENSION_S,
        });
    }
    let mesh = Mesh::new(model, t0, tau1, opts.endo_intervals)
        .map_err(|source| LinkError::Endo { iteration: 0, source })?;
    let mass_kg = model.mass_throttle(tau1).0;
    // The first endo solve's start: a warm Y, or None for the continuation from x⁽⁰⁾.
    let (mut r, mut v, mut y) = match start {
        LinkStart::Trajectory(guess) | LinkStart::Previous(LinkedSolution { endo: guess, .. }) => {
            let x = guess.interpolated_state(tau1);
            (x.position_m, x.velocity_m_s, Some(sample_unknowns(guess, model, &mesh)))
        }
        LinkStart::JunctionState { position_m, velocity_m_s } => (position_m, velocity_m_s, None),
    };
    let mut exo_prev: Option<ExoSolution> = match start {
        LinkStart::Previous(p) => Some(p.exo.clone()),
        _ => None,
    };
    let mut history = Vec::new();
    let mut anderson = Anderson::new(opts.anderson_depth);
    // The endo LU factors carried from one iteration to the next (chord steps): p̂ changes the
    // terminal rows' right-hand side only, their Jacobian [0 | I] is the same.
    let mut newton_state = NewtonState::new(opts.endo_newton.linear);
    for k in 0..opts.max_iterations {
        // Step 2: exo from x⁽ᵏ⁾(τ₁).
        let problem = ExoProblem::new(r, v, mass_kg, exo_arcs.to_vec())
            .map_err(|source| LinkError::Exo { iteration: k, source })?
            .with_scales(*model.scales());
        let warm = exo_prev
            .as_ref()
            .and_then(|p| ascent_exo::solve_warm(&problem, terminal, p, 0.0, &opts.exo).ok());
        let exo = match warm {
            Some(s) => s,
            None => ascent_exo::solve(&problem, terminal, &opts.exo)
                .map_err(|source| LinkError::Exo { iteration: k, source })?,
        };
        let (p_r, p_v) = exo.initial_costate_nd();
        // Step 3: endo on [t₀, τ₁] with p(τ₁) = p̂.
        let junction = JunctionCostate { p_r, p_v };
        // The warm solves leave out the node table: only the last iteration's is kept.
        let endo = match y.take() {
            Some(mut y0) => {
                if k == 0 {
                    let s = p_v.norm() / final_p_v(&y0).norm();
                    scale_costate(&mut y0, s);
                }
                solve_warm_without_nodes(
                    model,
                    initial,
                    &junction,
                    mesh.clone(),
                    y0,
                    &opts.endo_newton,
                    &mut newton_state,
                )
                .map(EndoIterate::Warm)
            }
            None => {
                let guess = VacuumGuess { final_position_m: r, final_velocity_m_s: v, p_r, p_v };
                let y0 = linear_guess(model, &mesh, initial, &guess);
                let mut c = ContinuationOptions::auto();
                c.newton = opts.endo_newton;
                solve_with_continuation(model, initial, &junction, mesh.clone(), y0, &c)
                    .map(EndoIterate::Full)
            }
        }
        .map_err(|source| LinkError::Endo { iteration: k, source })?;
        let (r_new, v_new) = endo.final_position_velocity(model)?;
        let dr = (r_new - r).norm();
        let dv = (v_new - v).norm();
        history.push(LinkIterate {
            iteration: k,
            position_change_m: dr,
            velocity_change_m_s: dv,
            exo_iterations: exo.stats().n_iterations,
            endo_iterations: endo.newton_iterations(),
            final_time_s: tau1 + exo.final_time_s(),
            final_mass_kg: exo.final_mass_kg(),
        });
        y = Some(endo.unknowns_nd().to_vec());
        // Step 4.
        let converged = dr <= opts.position_tolerance_m && dv <= opts.velocity_tolerance_m_s;
        if converged || k + 1 == opts.max_iterations {
            let termination =
                if converged { LinkTermination::Converged } else { LinkTermination::MaxIterations };
            let endo = endo
                .into_solution(model)
                .map_err(|source| LinkError::Endo { iteration: k, source })?;
            return Ok(LinkedSolution { endo, exo, junction_time_s: tau1, history, termination });
        }
        // Eq. (1), or its Anderson-accelerated form on the nd junction state.
        let (l, u) = (model.scales().length_m(), model.scales().speed_m_s());
        let x = pack(&(r / l), &(v / u));
        let f = pack(&((r_new - r) / l), &((v_new - v) / u));
        let x_next = anderson.next(x, f, opts.relaxation);
        r = Vector3::new(x_next[0], x_next[1], x_next[2]) * l;
        v = Vector3::new(x_next[3], x_next[4], x_next[5]) * u;
        exo_prev = Some(exo);
    }
    Err(LinkError::InvalidOption {
        name: "max_iterations",
        value: opts.max_iterations as f64,
        allowed: ">= 1",
    })
}

/// One iteration's endo solution: a warm solve without its node table, or the continuation's
/// full solution (module doc).
enum EndoIterate {
    Warm(SolutionWithoutNodes),
    Full(Solution),
}

impl EndoIterate {
    fn unknowns_nd(&self) -> &[f64] {
        match self {
            Self::Warm(s) => s.unknowns_nd(),
            Self::Full(s) => s.unknowns_nd(),
        }
    }

    fn newton_iterations(&self) -> usize {
        match self {
            Self::Warm(s) => s.counters().newton_iterations,
            Self::Full(s) => s.counters.newton_iterations,
        }
    }

    /// x̃(τ₁): position (m) and velocity (m/s) at the last node.
    fn final_position_velocity(
        &self,
        model: &EndoModel,
    ) -> Result<(Vector3<f64>, Vector3<f64>), LinkError> {
        match self {
            Self::Warm(s) => Ok(s.final_position_velocity(model)),
            Self::Full(s) => match s.nodes.last() {
                Some(end) => Ok((end.position_m, end.velocity_m_s)),
                None => Err(LinkError::ShortGuess { nodes: 0 }),
            },
        }
    }

    fn into_solution(self, model: &EndoModel) -> Result<Solution, EndoError> {
        match self {
            Self::Warm(s) => s.complete(model),
            Self::Full(s) => Ok(s),
        }
    }
}

fn check_options(opts: &LinkOptions) -> Result<(), LinkError> {
    let bad = |name, value, allowed| Err(LinkError::InvalidOption { name, value, allowed });
    if !(opts.relaxation > 0.0 && opts.relaxation <= 1.0) {
        return bad("relaxation", opts.relaxation, "(0, 1]");
    }
    if !(opts.position_tolerance_m > 0.0 && opts.position_tolerance_m.is_finite()) {
        return bad("position_tolerance_m", opts.position_tolerance_m, "(0, inf)");
    }
    if !(opts.velocity_tolerance_m_s > 0.0 && opts.velocity_tolerance_m_s.is_finite()) {
        return bad("velocity_tolerance_m_s", opts.velocity_tolerance_m_s, "(0, inf)");
    }
    if opts.max_iterations == 0 {
        return bad("max_iterations", 0.0, ">= 1");
    }
    if opts.endo_intervals < 2 {
        return bad("endo_intervals", opts.endo_intervals as f64, ">= 2");
    }
    Ok(())
}

/// A 6-vector from (r, V).
fn pack(r: &Vector3<f64>, v: &Vector3<f64>) -> SVector<f64, 6> {
    SVector::<f64, 6>::new(r[0], r[1], r[2], v[0], v[1], v[2])
}

/// Anderson acceleration of the relaxed fixed-point iteration x ← x + ε f(x), f = M(x) − x
/// (Walker & Ni, *Anderson acceleration for fixed-point iterations*, SIAM J. Numer. Anal. 49,
/// 2011, eq. 2.1 with mixing β = ε): with the last m differences ΔX, ΔF of iterates and
/// residuals, γ = argmin ‖f − ΔF γ‖ and x⁺ = x + ε f − (ΔX + ε ΔF) γ. With m = 0 it is eq. (1).
///
/// Why: on the X-33 link at τ₁ = 200 s the linearised map M has one oscillating mode
/// (eigenvalue ≈ −2.9: eq. 1 diverges with ε = 1 and stalls with ε = 0.5) and one slow one
/// (ε = 0.25 contracts by only 0.74 per iteration); no single ε serves both, while the least-
/// squares step of Anderson's method does (crate test
/// `anderson_and_plain_relaxation_reach_the_same_fixed_point`).
#[derive(Debug, Clone)]
pub struct Anderson {
    depth: usize,
    last: Option<(SVector<f64, 6>, SVector<f64, 6>)>,
    dx: Vec<SVector<f64, 6>>,
    df: Vec<SVector<f64, 6>>,
}

impl Anderson {
    /// Depth m (0: plain relaxation).
    pub fn new(depth: usize) -> Self {
        Self { depth, last: None, dx: Vec::new(), df: Vec::new() }
    }

    /// The next iterate from x and f = M(x) − x.
    pub fn next(&mut self, x: SVector<f64, 6>, f: SVector<f64, 6>, eps: f64) -> SVector<f64, 6> {
        if self.depth == 0 {
            return x + f * eps;
        }
        if let Some((x0, f0)) = self.last {
            self.dx.push(x - x0);
            self.df.push(f - f0);
            if self.dx.len() > self.depth {
                self.dx.remove(0);
                self.df.remove(0);
            }
        }
        self.last = Some((x, f));
        let m = self.df.len();
        if m == 0 {
            return x + f * eps;
        }
        let dfm = DMatrix::from_fn(6, m, |i, j| self.df[j][i]);
        let rhs = DVector::from_fn(6, |i, _| f[i]);
        let gamma = match dfm.svd(true, true).solve(&rhs, 1e-12) {
            Ok(g) if g.iter().all(|v| v.is_finite()) => g,
            _ => return x + f * eps,
        };
        let mut next = x + f * eps;
        for j in 0..m {
            next -= (self.dx[j] + self.df[j] * eps) * gamma[j];
        }
        next
    }
}

/// The nodes of `sol` bracketing `t_s` and the linear weight of the later one.
fn bracket(sol: &Solution, t_s: f64) -> (usize, f64) {
    let n = sol.nodes.len();
    let j = sol.nodes.partition_point(|nd| nd.time_s <= t_s).clamp(1, n - 1);
    let (a, b) = (&sol.nodes[j - 1], &sol.nodes[j]);
    // Past the last node (at most GUESS_EXTENSION_S): linear extrapolation of the last interval.
    let w = ((t_s - a.time_s) / (b.time_s - a.time_s)).max(0.0);
    (j, w)
}

/// The unknowns Y (nd) of `mesh` sampled linearly from `sol`'s nodes.
fn sample_unknowns(sol: &Solution, model: &EndoModel, mesh: &Mesh) -> Vec<f64> {
    let sc = model.scales();
    let mut y = Vec::with_capacity(12 * (mesh.n_intervals() + 1));
    for &t_nd in mesh.times_nd() {
        let (j, w) = bracket(sol, sc.dim_time(t_nd));
        let (a, b) = (&sol.nodes[j - 1], &sol.nodes[j]);
        let r = a.position_m.lerp(&b.position_m, w) / sc.length_m();
        let v = a.velocity_m_s.lerp(&b.velocity_m_s, w) / sc.speed_m_s();
        let p_r = a.p_r.lerp(&b.p_r, w);
        let p_v = a.p_v.lerp(&b.p_v, w);
        for part in [r, v, p_r, p_v] {
            y.extend(part.iter());
        }
    }
    y
}

/// p_V at the last node of Y.
fn final_p_v(y: &[f64]) -> Vector3<f64> {
    let n = y.len();
    Vector3::new(y[n - 3], y[n - 2], y[n - 1])
}

/// Multiplies every costate entry of Y by `s` (the endo problem is homogeneous in p).
fn scale_costate(y: &mut [f64], s: f64) {
    for node in y.chunks_mut(12) {
        node[6..].iter_mut().for_each(|p| *p *= s);
    }
}
