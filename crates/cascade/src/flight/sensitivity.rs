//! Sensitivities in space: how a flight's state at a time ([`Space::sensitivity`]), and
//! its catch at a height ([`Space::catch_sensitivity`]), move with the launch velocity and
//! the release point.
//!
//! Every flight in space is a planar flight in the frame of the air (`space.rs`), in the
//! vertical plane of the air-relative horizontal velocity u_h ê. Its planar sensitivities
//! S = ∂(x, y, vx, vy)/∂(u_h, u_y) come from the variational equations of the model's drag
//! ([`DragLaw::sensitivity`](super::DragLaw::sensitivity)), or in closed form where drag
//! acts on each component separately ([`FlightModel::separable_response`]). A velocity
//! change across the plane, along ê⊥, turns the plane by δv/u_h and so moves the position
//! by x(τ)/u_h along ê⊥ (and the velocity by vx(τ)/u_h): for a flight straight up, where
//! u_h = 0, every horizontal direction is ê and that factor is S's own ∂x/∂u_h. The wind
//! is constant, so a launch change is the same in the ground frame and the air's.
//!
//! The catch is where the flight comes down to a fixed height. With the state's
//! sensitivity J = ∂r(T)/∂v0 at the flight time T and the ground velocity V at the catch,
//! the implicit function theorem on y(T) = h gives δT = -(J_y·δv0)/V_y and δr_h = J_h δv0 +
//! V_h δT. A release point moved by δp moves the whole flight by δp (the field is the same
//! everywhere) while the catch height stays where the hand is: δT = -δp_y/V_y, δr_h = δp_h
//! + V_h δT.

use super::space::{Flight3, Launch3, Space, State3, Vec3};
use super::{FlightError, FlightModel};

/// The tolerance of the variational equations behind a reported Jacobian (relative, in
/// the flight's own units): far below the finite differences that check it (1e-8).
const SENSITIVITY_TOL: f64 = 1e-12;

/// A state in space at a time and its sensitivities to the launch velocity
/// ([`Space::sensitivity`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Sensitivity3 {
    /// The state at τ, relative to the release point.
    pub state: State3,
    /// ∂r(τ)/∂v0: row i is position component i, column j launch component j; s.
    pub position_per_velocity_s: [[f64; 3]; 3],
    /// ∂v(τ)/∂v0, dimensionless.
    pub velocity_per_velocity: [[f64; 3]; 3],
}

/// A flight to a catch height and how its catch moves ([`Space::catch_sensitivity`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct CatchSensitivity {
    /// The flight to the catch height.
    pub flight: Flight3,
    /// ∂(catch x, catch z)/∂(v0x, v0y, v0z), s.
    pub position_per_velocity_s: [[f64; 3]; 2],
    /// ∂T/∂(v0x, v0y, v0z), s²/m.
    pub time_per_velocity_s2_m: Vec3,
    /// ∂(catch x, catch z)/∂(release x, y, z), dimensionless.
    pub position_per_release: [[f64; 3]; 2],
    /// ∂T/∂(release x, y, z), s/m.
    pub time_per_release_s_m: Vec3,
}

impl<M: FlightModel> Space<M> {
    /// The state of `launch` at `tau_s` ≥ 0 ([`Param::ShiftedTime`](crate::param::Param))
    /// and its exact sensitivities to the launch velocity (module docs). A model with
    /// neither a drag law nor a separable response is a [`FlightError::Unsupported`].
    pub fn sensitivity(&self, launch: &Launch3, tau_s: f64) -> Result<Sensitivity3, FlightError> {
        let (planar, dir, _) = self.in_air(launch, 0.0)?;
        let m = self.model();
        let s = match (m.separable_response(tau_s), m.drag_law()) {
            (Some([f, fv]), _) => {
                let st = m.state(&planar, tau_s)?;
                super::Sensitivity {
                    state: st,
                    jacobian: [[f, 0.0], [0.0, f], [fv, 0.0], [0.0, fv]],
                }
            }
            (None, Some(law)) => law.sensitivity(
                m.gravity_m_s2(),
                &planar,
                tau_s,
                super::aim::tolerance(SENSITIVITY_TOL),
            )?,
            (None, None) => {
                return Err(FlightError::Unsupported {
                    model: m.name(),
                    what: "sensitivities",
                })
            }
        };
        let uh = planar.vx_m_s();
        let j = s.jacobian;
        let (across_r, across_v) = if uh > 0.0 {
            (s.state.x_m / uh, s.state.vx_m_s / uh)
        } else {
            (j[0][0], j[2][0])
        };
        // the plane's basis in the ground frame: ê (along), ŷ, ê⊥ (across)
        let basis = [
            [dir[0], 0.0, dir[1]],
            [0.0, 1.0, 0.0],
            [-dir[1], 0.0, dir[0]],
        ];
        let local_r = [
            [j[0][0], j[0][1], 0.0],
            [j[1][0], j[1][1], 0.0],
            [0.0, 0.0, across_r],
        ];
        let local_v = [
            [j[2][0], j[2][1], 0.0],
            [j[3][0], j[3][1], 0.0],
            [0.0, 0.0, across_v],
        ];
        // world = Σ_ab basis[a] local[a][b] basis[b]ᵀ
        let world = |local: [[f64; 3]; 3]| {
            let mut out = [[0.0; 3]; 3];
            for (i, row) in out.iter_mut().enumerate() {
                for (k, cell) in row.iter_mut().enumerate() {
                    *cell = (0..3)
                        .flat_map(|a| (0..3).map(move |b| (a, b)))
                        .map(|(a, b)| basis[a][i] * local[a][b] * basis[b][k])
                        .sum();
                }
            }
            out
        };
        Ok(Sensitivity3 {
            state: self.state(launch, tau_s)?,
            position_per_velocity_s: world(local_r),
            velocity_per_velocity: world(local_v),
        })
    }

    /// The flight of `launch` to `catch_height_m` (relative to the release, as in
    /// [`Space::flight`]) and how its catch (the horizontal position where it comes down
    /// to that height, and the flight time) moves with the launch velocity and the release
    /// point, to first order (module docs). A catch the ball meets level (V_y = 0) has no
    /// first-order answer: [`FlightError::Unsupported`].
    pub fn catch_sensitivity(
        &self,
        launch: &Launch3,
        catch_height_m: f64,
    ) -> Result<CatchSensitivity, FlightError> {
        let flight = self.flight(launch, catch_height_m)?;
        let s = self.sensitivity(launch, flight.flight_time_s)?;
        let v = flight.landing_velocity_m_s;
        if v[1].is_nan() || v[1] >= 0.0 {
            return Err(FlightError::Unsupported {
                model: self.model().name(),
                what: "sensitivities of a catch met level",
            });
        }
        let j = s.position_per_velocity_s;
        let dt_dv: Vec3 = std::array::from_fn(|k| -j[1][k] / v[1]);
        let dt_dp: Vec3 = [0.0, -1.0 / v[1], 0.0];
        let row = |i: usize| -> [f64; 3] { std::array::from_fn(|k| j[i][k] + v[i] * dt_dv[k]) };
        let row_p = |i: usize| -> [f64; 3] {
            std::array::from_fn(|k| f64::from(u8::from(i == k)) + v[i] * dt_dp[k])
        };
        Ok(CatchSensitivity {
            flight,
            position_per_velocity_s: [row(0), row(2)],
            time_per_velocity_s2_m: dt_dv,
            position_per_release: [row_p(0), row_p(2)],
            time_per_release_s_m: dt_dp,
        })
    }
}
