//! `saltus check`: what a case will do, before it does it.

use saltus::case::Case;
use saltus::derived::{added_mass_response_time, settling};
use saltus::forces::drag::DragLaw;
use saltus::systems::run::Simulation;
use saltus::systems::spawn::grains;
use std::fmt::Write;

pub fn report(case: &Case) -> String {
    let mut s = String::new();
    let w = &mut s;
    let fluid = &case.fluid;
    let nu = fluid.nu();
    let g = nalgebra::Vector3::from(case.gravity).norm();
    let _ = writeln!(w, "case            {} — valid", case.name);
    if !case.description.is_empty() {
        let _ = writeln!(w, "description     {}", case.description);
    }
    let _ = writeln!(
        w,
        "fluid           {:?}, rho_f = {} kg/m^3, nu = {:.6e} m^2/s, mu = {:.6e} Pa s",
        fluid.kind,
        fluid.density,
        nu,
        nu * fluid.density
    );
    let _ = writeln!(w, "gravity         {:?} m/s^2", case.gravity);
    let on = case.forces.enabled();
    let _ = writeln!(w, "forces on       {}", if on.is_empty() { "none".to_string() } else { on.join(", ") });
    match Simulation::new(case, None) {
        Ok(mut sim) => {
            let _ = writeln!(w, "step schedule   {}", sim.system_names().join(" -> "));
        }
        Err(e) => {
            let _ = writeln!(w, "step schedule   cannot be built: {e}");
        }
    }
    let t = &case.time;
    let _ = writeln!(
        w,
        "time            dt = {:e} s, end = {} s, {} steps, {} frames every {} s, alpha_CN = {}",
        t.step,
        t.end,
        case.step_count(),
        (t.end / t.output_interval + 1e-9).floor() as u64 + 1,
        t.output_interval,
        case.integrator.crank_nicolson_alpha
    );
    let _ = writeln!(w, "output          {}", case.output_path());

    let mut classes: Vec<(f64, f64, usize)> = Vec::new();
    for gr in grains(case) {
        match classes.iter_mut().find(|c| c.0 == gr.diameter && c.1 == gr.density) {
            Some(c) => c.2 += 1,
            None => classes.push((gr.diameter, gr.density, 1)),
        }
    }
    let law = case.forces.drag.as_ref().map(|d| d.law).unwrap_or(DragLaw::SchillerNaumann);
    for (d, rho_p, n) in classes {
        let st = settling(law, d, rho_p, fluid.density, nu, g);
        let _ =
            writeln!(w, "particles       {n} x D = {d:e} m, rho_p = {rho_p} kg/m^3 (s = {:.4})", rho_p / fluid.density);
        let _ = writeln!(
            w,
            "  tau_p         {:.5e} s (Stokes response time), dt/tau_p = {:.4e}",
            st.tau_p,
            t.step / st.tau_p
        );
        if let Some(am) = &case.forces.added_mass {
            let tau_a = added_mass_response_time(d, rho_p, fluid.density, nu, am.coefficient);
            let _ = writeln!(
                w,
                "  tau_A         {tau_a:.5e} s (with added mass C_m = {}), dt/tau_A = {:.4e}",
                am.coefficient,
                t.step / tau_a
            );
        }
        if case.forces.drag.is_some() && case.forces.buoyancy_gravity.is_some() && g > 0.0 {
            let _ = writeln!(
                w,
                "  terminal      w_t = {:.5e} m/s ({:?}), Re_t = {:.4}, C_d(Re_t) = {:.4}",
                st.terminal_velocity, law, st.terminal_reynolds, st.terminal_cd
            );
        }
    }
    s
}
