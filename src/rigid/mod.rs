//! Rigid bodies: shapes, prescribed and free motion, contact detection, and
//! what a solved step says of them (loads, energy).
//!
//! The bodies' rows and columns in the conic program — contact cones with
//! the soil and between rigid bodies, free bodies' inertia — are assembled with the rest of the program
//! ([`crate::assembly::contact`]).

mod contact;
mod loads;
mod motion;
mod touch;

pub use contact::*;
pub use loads::*;
pub use motion::*;
pub use touch::*;

use crate::scene::{Interface, RigidBody, Shape};
/// A rigid body during a run.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Rigid {
    /// Name (from the scene).
    pub name: String,
    /// Current shape.
    pub shape: Shape,
    /// Velocity: prescribed for the coming step, or (free body) the
    /// velocity at the end of the last step.
    pub velocity: [f64; 2],
    /// Interface with the soil; also the law of a free body's contact with
    /// this body when it is not free ([`crate::assembly::body_contact_cone`]).
    pub interface: Interface,
    /// Accumulated displacement (of the reference point).
    pub displacement: [f64; 2],
    /// How the body moves.
    #[serde(default)]
    pub motion: Motion,
    /// Reference point: the centroid; moments are taken about it.
    #[serde(default)]
    pub reference: [f64; 2],
    /// Angular velocity ω (counter-clockwise), zero unless free.
    #[serde(default)]
    pub omega: f64,
    /// Accumulated rotation (radians, counter-clockwise).
    #[serde(default)]
    pub angle: f64,
}

impl Rigid {
    /// A rigid body at its initial position, under gravity `g`, for a first
    /// step of length `dt` (a velocity table is read at mid-step).
    pub fn new(b: &RigidBody, gravity: [f64; 2], dt: f64) -> Self {
        let mut r = Rigid {
            name: b.name.clone(),
            shape: b.shape.clone(),
            velocity: b.velocity,
            interface: b.interface,
            displacement: [0.0, 0.0],
            motion: Motion::of(b, gravity),
            reference: b.shape.centroid(),
            omega: if b.motion == crate::scene::MotionKind::Free {
                b.angular_velocity
            } else {
                0.0
            },
            angle: 0.0,
        };
        r.set_time(0.0, dt);
        r
    }

    /// Sets a prescribed table velocity for the step from `t` to `t + dt`
    /// (its value at mid-step, exact for a linear segment); no effect on
    /// other motions.
    pub fn set_time(&mut self, t: f64, dt: f64) {
        if let Motion::Table(table) = &self.motion {
            self.velocity = table_velocity(table, t + 0.5 * dt);
        }
    }

    /// Whether a prescribed body is still from time `t` on: a constant
    /// velocity of zero, or a table whose velocity is zero at `t` and at
    /// every later row (so zero ever after). A free body counts as still:
    /// its kinetic energy is the step's. A run may end at rest only while
    /// every body is (`time.stop_at_rest`): a gate still rising will let
    /// more soil out.
    pub fn still_from(&self, t: f64) -> bool {
        match &self.motion {
            Motion::Free { .. } => true,
            Motion::Prescribed => self.velocity == [0.0, 0.0],
            Motion::Table(table) => {
                table_velocity(table, t) == [0.0, 0.0]
                    && table
                        .iter()
                        .filter(|row| row[0] > t)
                        .all(|row| row[1] == 0.0 && row[2] == 0.0)
            }
        }
    }

    /// Whether the body's velocity is an unknown of the step.
    pub fn is_free(&self) -> bool {
        self.motion.is_free()
    }

    /// Moves the body by `Δt·V` (its current velocity, no rotation).
    pub fn advance(&mut self, dt: f64) {
        let d = [dt * self.velocity[0], dt * self.velocity[1]];
        self.shape = self.shape.translated(d);
        self.reference = [self.reference[0] + d[0], self.reference[1] + d[1]];
        self.displacement[0] += d[0];
        self.displacement[1] += d[1];
    }

    /// Backward-Euler move of a free body with the solved velocity `v` and
    /// angular velocity `omega`: translate by `Δt·v`, then rotate by `Δt·ω`
    /// about the (moved) reference point.
    pub fn advance_free(&mut self, dt: f64, v: [f64; 2], omega: f64) {
        self.velocity = v;
        self.omega = omega;
        self.advance(dt);
        self.shape = self.shape.rotated(self.reference, dt * omega);
        self.angle += dt * omega;
    }

    /// Velocity of the body's material point at `x` for body velocity `v`
    /// and angular velocity `omega`: `v + ω × (x − x_ref)`.
    pub fn point_velocity(&self, v: [f64; 2], omega: f64, x: [f64; 2]) -> [f64; 2] {
        let r = [x[0] - self.reference[0], x[1] - self.reference[1]];
        [v[0] - omega * r[1], v[1] + omega * r[0]]
    }

    /// Width of the body across its direction of motion (for `F/(c·B)`).
    pub fn width_across_motion(&self) -> f64 {
        self.width_across(self.velocity)
    }

    /// Width of the body across direction `v` (its bounding box's in x
    /// when `v` is zero).
    pub fn width_across(&self, v: [f64; 2]) -> f64 {
        let (lo, hi) = self.shape.bbox();
        let s = v[0].hypot(v[1]);
        if s == 0.0 {
            return hi[0] - lo[0];
        }
        // Extent of the shape projected on the direction normal to V.
        let t = [-v[1] / s, v[0] / s];
        let pts = match &self.shape {
            Shape::Circle { radius, .. } => return 2.0 * radius,
            _ => self.shape.vertices(),
        };
        let proj: Vec<f64> = pts.iter().map(|p| p[0] * t[0] + p[1] * t[1]).collect();
        proj.iter().cloned().fold(f64::MIN, f64::max)
            - proj.iter().cloned().fold(f64::MAX, f64::min)
    }
}
