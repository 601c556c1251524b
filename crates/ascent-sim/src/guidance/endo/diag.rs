//! Diagnostics of the closed-loop endo guidance (stderr only, off unless an environment
//! variable is set; used to find why the told ≠ flown wind case fails, see the parent module
//! doc "Winds"):
//! - `ASCENT_ENDO_TRACE`: one `TRACE` and one `STATE` line per cycle: the previous solution's
//!   prediction at the cycle time (cubic Hermite between its nodes) vs the navigation state,
//!   Newton iterations, ‖E‖, t_f, α and qα at the first two nodes (`*` = on the |qα| limit),
//!   told vs actual wind at the vehicle, Earth-relative speed and flight-path angle, and the
//!   number of qα-limited nodes of the solution;
//! - `ASCENT_ENDO_COLDCHECK`: every third cycle also a cold solve from the same state (is the
//!   warm solution the one a cold start finds?);
//! - `ASCENT_ENDO_JSCAN=t`: at cycle `t`, the α status of every node, the t_f sensitivity to
//!   velocity/position perturbations of the initial state (`ASCENT_ENDO_SENS_SCALE`,
//!   `ASCENT_ENDO_SENS_AD` for the AD Jacobian) and, unless `ASCENT_ENDO_SENS_ONLY`, J(t_f) − J*
//!   over t_f ± 18 s (is the secant's root unique?).

use ascent_endo::{Solution, WindField};
use nalgebra::Vector3;

use super::EndoPhase;
use crate::flight::{NavState, VehicleStatus};
use crate::guidance::CycleKind;

impl EndoPhase {
    /// Diagnostic line per solved cycle (env `ASCENT_ENDO_TRACE`): the previous solution's
    /// prediction at `t_s` vs the navigation state, the new t_f, the first node's α and qα, and
    /// the told vs actual wind at the vehicle.
    pub(super) fn trace(
        &self,
        t_s: f64,
        nav: &NavState,
        status: &VehicleStatus,
        sol: &Solution,
        kind: CycleKind,
        last: Option<&Solution>,
    ) {
        let r_p = self.setup.dcm_p_eci.apply(&nav.r_eci_m);
        let v_p = self.setup.dcm_p_eci.apply(&nav.v_eci_m_s);
        let (mut dr, mut dv, mut dspeed, mut dalt) = (f64::NAN, f64::NAN, f64::NAN, f64::NAN);
        if let Some(prev) = last
            && let Some(w) =
                prev.nodes.windows(2).find(|w| w[0].time_s <= t_s && t_s <= w[1].time_s)
        {
            let (a, b) = (&w[0], &w[1]);
            let h = b.time_s - a.time_s;
            let s = (t_s - a.time_s) / h;
            let (h00, h10, h01, h11) = (
                2.0 * s.powi(3) - 3.0 * s * s + 1.0,
                s.powi(3) - 2.0 * s * s + s,
                -2.0 * s.powi(3) + 3.0 * s * s,
                s.powi(3) - s * s,
            );
            let rp = a.position_m * h00
                + a.velocity_m_s * (h10 * h)
                + b.position_m * h01
                + b.velocity_m_s * (h11 * h);
            let vp = a.velocity_m_s * (1.0 - s) + b.velocity_m_s * s;
            dr = (r_p - rp).norm();
            dv = (v_p - vp).norm();
            dspeed = v_p.norm() - vp.norm();
            dalt = r_p.norm() - rp.norm();
        }
        let told = self.setup.guidance_wind.wind(&r_p).velocity_m_s;
        let actual = self.setup.wind.as_ref().map_or(Vector3::zeros(), |w| {
            let pw = ascent_endo::ProfileWind {
                profile: w.pair.actual.clone(),
                pole_unit: self.setup.north_p,
                surface_radius_m: self.setup.surface_radius_m,
            };
            pw.wind(&r_p).velocity_m_s
        });
        let n0 = &sol.nodes[0];
        let n1 = &sol.nodes[1];
        let v_rel = v_p - self.setup.earth_rotation_p_rad_s.cross(&r_p);
        let gamma = (r_p.normalize().dot(&v_rel) / v_rel.norm()).asin().to_degrees();
        let n_lim = sol
            .nodes
            .iter()
            .filter(|n| n.alpha_status == ascent_endo::AlphaStatus::QAlphaLimited)
            .count();
        let last_lim = sol
            .nodes
            .iter()
            .rev()
            .find(|n| n.alpha_status == ascent_endo::AlphaStatus::QAlphaLimited)
            .map_or(f64::NAN, |n| n.time_s);
        eprintln!(
            "STATE t {t_s:.0}: V_rel {:.2} m/s gamma {gamma:.3} deg alt {:.1} m mass {:.1} kg | q-alpha-limited nodes {n_lim}, last at {last_lim:.0} s",
            v_rel.norm(),
            r_p.norm() - self.setup.surface_radius_m,
            nav.mass_kg
        );
        if let Some(t_scan) =
            std::env::var("ASCENT_ENDO_JSCAN").ok().and_then(|v| v.parse::<f64>().ok())
            && (t_s - t_scan).abs() < 0.5
            && let Ok(model) = self.setup.model(t_s, nav.mass_kg)
        {
            let init = self.setup.initial_state(t_s, &nav.r_eci_m, &nav.v_eci_m_s);
            let mut opts = self.setup.final_time_options(self.n_intervals());
            if std::env::var_os("ASCENT_ENDO_SENS_AD").is_some() {
                opts.continuation.newton.jacobian = ascent_endo::JacobianMethod::ForwardAd;
            }
            let v_scale = self.setup.scales.speed_m_s();
            let statuses: Vec<String> = sol
                .nodes
                .iter()
                .map(|n| {
                    format!("{:.0}:{:?}:{:.2}", n.time_s, n.alpha_status, n.alpha_rad.to_degrees())
                })
                .collect();
            eprintln!("STATUS t {t_s:.0}: {}", statuses.join(" "));
            let up = init.position_m.normalize();
            let fwd = (init.velocity_m_s - up * up.dot(&init.velocity_m_s)).normalize();
            let side = up.cross(&fwd);
            let k: f64 = std::env::var("ASCENT_ENDO_SENS_SCALE")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(1.0);
            let (up, fwd, side) = (up * k, fwd * k, side * k);
            for (name, dr, dv) in [
                ("v_up +k m/s", Vector3::zeros(), up),
                ("v_fwd +k m/s", Vector3::zeros(), fwd),
                ("v_side +k m/s", Vector3::zeros(), side),
                ("r_up +10k m", up * 10.0, Vector3::zeros()),
                ("r_fwd +10k m", fwd * 10.0, Vector3::zeros()),
            ] {
                let pert = ascent_endo::InitialState {
                    time_s: t_s,
                    position_m: init.position_m + dr,
                    velocity_m_s: init.velocity_m_s + dv,
                };
                match ascent_endo::solve_free_final_time(
                    &model,
                    &pert,
                    &*self.setup.terminal,
                    self.setup.target_energy_nd,
                    sol.final_time_s(),
                    ascent_endo::Start::Warm(sol),
                    &opts,
                ) {
                    Ok(x) => eprintln!(
                        "SENS t {t_s:.0} {name} (k {k}): dtf {:+.4} s, it {}, da0 {:+.3} deg",
                        x.final_time_s() - sol.final_time_s(),
                        x.counters.newton_iterations,
                        (x.nodes[0].alpha_rad - sol.nodes[0].alpha_rad).to_degrees()
                    ),
                    Err(e) => eprintln!("SENS t {t_s:.0} {name}: failed {e}"),
                }
            }
            for dir in [-1.0, 1.0] {
                if std::env::var_os("ASCENT_ENDO_SENS_ONLY").is_some() {
                    break;
                }
                let mut prev = sol.clone();
                for k in 1..=12 {
                    let tf = sol.final_time_s() + dir * 1.5 * f64::from(k);
                    let r =
                        prev.remesh(&model, t_s, tf, self.n_intervals()).and_then(|(mesh, y)| {
                            ascent_endo::solve_warm(
                                &model,
                                &init,
                                &*self.setup.terminal,
                                mesh,
                                y,
                                &opts.continuation.newton,
                            )
                        });
                    match r {
                        Ok(x) => {
                            let dj = x.final_energy_nd - self.setup.target_energy_nd;
                            let v_f = x.nodes.last().map_or(f64::NAN, |n| n.velocity_m_s.norm());
                            eprintln!(
                                "JSCAN t {t_s:.0} tf {tf:.2}: J-J* {dj:+.3e} (V_f {v_f:.2} m/s, x{v_scale:.0}) H {:.3e} a0 {:.2} deg qa0 {:.0} it {}",
                                x.final_hamiltonian_nd,
                                x.nodes[0].alpha_rad.to_degrees(),
                                x.nodes[0].q_alpha_pa_rad,
                                x.newton.iterations,
                            );
                            prev = x;
                        }
                        Err(e) => {
                            eprintln!("JSCAN t {t_s:.0} tf {tf:.2}: failed {e}");
                            break;
                        }
                    }
                }
            }
        }
        if std::env::var_os("ASCENT_ENDO_COLDCHECK").is_some() && (t_s as i64) % 3 == 0 {
            let c = self.setup.solve_cold(
                t_s,
                &nav.r_eci_m,
                &nav.v_eci_m_s,
                nav.mass_kg,
                status.core_propellant_kg,
                self.setup.closed_loop_mesh(self.n_intervals()),
                None,
            );
            match c {
                Ok(c) => eprintln!(
                    "COLDCHECK t {t_s:.0}: cold tf {:.3} (warm {:.3}), a0 {:.2} vs {:.2} deg, m_f {:.1} vs {:.1}",
                    c.final_time_s(),
                    sol.final_time_s(),
                    c.nodes[0].alpha_rad.to_degrees(),
                    n0.alpha_rad.to_degrees(),
                    c.nodes.last().map_or(f64::NAN, |n| n.mass_kg),
                    sol.nodes.last().map_or(f64::NAN, |n| n.mass_kg),
                ),
                Err(e) => eprintln!("COLDCHECK t {t_s:.0}: cold failed {e}"),
            }
        }
        let lim = self.setup.q_alpha_limit_pa_rad.unwrap_or(f64::INFINITY);
        eprintln!(
            "TRACE t {t_s:.0} {kind:?} it {} E {:.1e} tf {:.3} | pred err |dr| {dr:.1} m dalt {dalt:.1} m |dv| {dv:.2} dspeed {dspeed:.3} m/s | alt {:.0} | a0 {:.2} deg qa0 {:.0}{} a1 {:.2} qa1 {:.0}{} q0 {:.0} | wind told-actual {:.2} m/s (told {:.1})",
            sol.counters.newton_iterations,
            sol.newton.residual_norm,
            sol.final_time_s(),
            r_p.norm() - self.setup.surface_radius_m,
            n0.alpha_rad.to_degrees(),
            n0.q_alpha_pa_rad,
            if n0.q_alpha_pa_rad.abs() >= 0.999 * lim { "*" } else { "" },
            n1.alpha_rad.to_degrees(),
            n1.q_alpha_pa_rad,
            if n1.q_alpha_pa_rad.abs() >= 0.999 * lim { "*" } else { "" },
            n0.q_pa,
            (told - actual).norm(),
            told.norm(),
        );
    }
}
