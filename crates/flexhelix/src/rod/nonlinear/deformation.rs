//! The nonlinear equilibrium read through the theory-independent [`Deformation`], and the
//! loads it carries on its deformed configuration.

use super::gauss::basis;
use super::loads::{LocalValue, Node};
use super::rest::RestCurve;
use super::solution::NonlinearSolution;
use crate::geometry::Helix;
use crate::numerics::vec3::{Vec3, add, norm};
use crate::rod::{Deformation, RodState};

impl NonlinearSolution {
    /// Force and torque per length (K, N), lab, SI, acting at s on the deformed rod: the local
    /// loads at the deformed r(s), d_i(s), plus the nonlocal drag interpolated in its panel.
    pub fn load_density(&self, s: f64) -> (Vec3, Vec3) {
        let s = s.clamp(0.0, self.length());
        let f = self.frame(s);
        let node = Node { index: usize::MAX, s, r: self.position(s), d: [f.n, f.b, f.t] };
        let lambda = self.lambda();
        let mut lv = LocalValue::default();
        for l in &self.loads.local {
            l.add_to(lambda, &node, &mut lv);
        }
        let mut k = lv.k;
        if let Some(kv) = &self.k_nonlocal {
            let mesh = &self.mesh;
            let x = (s / self.model.units.len / mesh.h).clamp(0.0, mesh.panels as f64);
            let p = (x.floor() as usize).min(mesh.panels - 1);
            let ns = mesh.stages();
            let w = basis(&mesh.tab.c, x - p as f64);
            let (g, _) = self.model.nonlocal_scaling.factor(lambda);
            let mut kn = [0.0; 3];
            for (j, wj) in w.iter().enumerate() {
                for c in 0..3 {
                    kn[c] += wj * kv[p * ns + j][c] * g * self.model.units.kdens;
                }
            }
            k = add(k, kn);
        }
        (k, lv.n)
    }
}

impl Deformation for NonlinearSolution {
    fn rest_position(&self, s: f64) -> Vec3 {
        self.rest().position(s)
    }
    fn rest_helix(&self) -> Option<&Helix> {
        match self.rest().curve() {
            RestCurve::Helix(h) => Some(h),
            RestCurve::Straight { .. } => None,
        }
    }
    fn load_density(&self, s: f64) -> Option<(Vec3, Vec3)> {
        Some(NonlinearSolution::load_density(self, s))
    }
    fn length(&self) -> f64 {
        NonlinearSolution::length(self)
    }
    fn state(&self, s: f64) -> RodState {
        NonlinearSolution::state(self, s)
    }
    fn tip(&self) -> RodState {
        NonlinearSolution::tip(self)
    }
    fn sample(&self, n: usize) -> Vec<RodState> {
        NonlinearSolution::sample(self, n)
    }
    fn dz(&self) -> f64 {
        NonlinearSolution::dz(self)
    }
    fn max_deflection(&self, samples: usize) -> (f64, f64) {
        self.sample(samples)
            .iter()
            .fold((0.0f64, 0.0f64), |(t, d), st| (t.max(norm(st.rotation)), d.max(norm(st.displacement))))
    }
}
